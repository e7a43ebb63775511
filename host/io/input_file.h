#pragma once
// Reading a user's file whole, and the one-line `InputError` every parser raises.
#include <cstddef>
#include <string>
#include <string_view>

#include "host/common/error.h"
#include "host/common/message.h"

namespace sigcl::io {

// The largest file any `load_*` wrapper reads into memory. Bigger files are refused before a
// byte is read, so a stray path to a disk image cannot exhaust memory.
constexpr std::size_t kMaxInputFileBytes = std::size_t(2) << 30;  // 2 GiB

// The whole file at `path`; `max_bytes` caps it (InputError naming the file when exceeded,
// when missing, or when it is a folder).
std::string read_input_file(const std::string& path, std::size_t max_bytes = kMaxInputFileBytes);

// The message helpers every parser reports through (host/common/message.h), under io:: too.
using sigcl::fail_input;
using sigcl::kMaxMessageChars;
using sigcl::number_text;
using sigcl::one_line;
using sigcl::quoted;

}  // namespace sigcl::io
