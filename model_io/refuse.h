#pragma once
// Every refusal of a model file is one line: "<file>: <what is wrong>".
#include <string>

#include "host/common/error.h"

namespace sigcl::model_io {

[[noreturn]] inline void refuse(const std::string& path, const std::string& what) {
  throw InputError(path + ": " + what);
}

}  // namespace sigcl::model_io
