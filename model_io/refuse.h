#pragma once
// Every refusal of a model file is one line: "<file>: <what is wrong>".
#include <string>

#include "host/common/error.h"
#include "host/common/message.h"

namespace sigcl::model_io {

[[noreturn]] inline void refuse(const std::string& path, const std::string& what) {
  throw InputError(one_line(path + ": " + what));  // names from the file may hold newlines
}

}  // namespace sigcl::model_io
