#pragma once
// Writing an output file so that a reader sees the old file or the whole new one, never a part:
// the bytes go to a temporary file in the same folder, are flushed to disk, then renamed over
// the target. On any failure the temporary file is removed and the target is left untouched.
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace sigcl::io {

// A folder that does not exist or cannot be written is the user's path (InputError); a write
// that fails half-way (disk full, file too large) is the machine's (RuntimeError).
void write_file_atomic(const std::string& path, std::string_view bytes);

// As above with the content produced by `produce`; if it throws, nothing is created.
void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& produce);

// Several files that appear together or not at all: add() writes each to a temporary file beside
// its target (flushed to disk) and commit() renames them all into place. Until commit, a failure
// or the set's destruction removes every temporary and leaves every target as it was. (The
// renames themselves are not one step: a rename failing between two of them, which writable
// folders of one file system do not do, would leave the earlier ones done.)
class AtomicFileSet {
 public:
  AtomicFileSet();
  ~AtomicFileSet();
  AtomicFileSet(const AtomicFileSet&) = delete;
  AtomicFileSet& operator=(const AtomicFileSet&) = delete;

  void add(const std::string& path, std::string_view bytes);  // errors as write_file_atomic
  void commit();
  const std::vector<std::string>& paths() const { return paths_; }

 private:
  struct Staged;
  std::vector<std::unique_ptr<Staged>> staged_;
  std::vector<std::string> paths_;
};

}  // namespace sigcl::io
