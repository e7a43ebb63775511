#pragma once
// Writing an output file so that a reader sees the old file or the whole new one, never a part:
// the bytes go to a temporary file in the same folder, are flushed to disk, then renamed over
// the target. On any failure the temporary file is removed and the target is left untouched.
#include <functional>
#include <ostream>
#include <string>
#include <string_view>

namespace sigcl::io {

// A folder that does not exist or cannot be written is the user's path (InputError); a write
// that fails half-way (disk full, file too large) is the machine's (RuntimeError).
void write_file_atomic(const std::string& path, std::string_view bytes);

// As above with the content produced by `produce`; if it throws, nothing is created.
void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& produce);

}  // namespace sigcl::io
