#include "host/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <vector>

#include "host/common/error.h"

namespace sigcl::io {
namespace {

std::string errno_text() { return std::strerror(errno); }

// Removes the temporary file unless the rename consumed it.
struct TempFile {
  std::string path;
  int fd = -1;
  bool renamed = false;
  ~TempFile() {
    if (fd >= 0) ::close(fd);
    if (!renamed && !path.empty()) ::unlink(path.c_str());
  }
};

mode_t default_mode() {
  const mode_t mask = ::umask(0);
  ::umask(mask);
  return 0666 & ~mask;
}

// The bytes in a flushed, closed temporary file beside `path`, not yet renamed.
std::unique_ptr<TempFile> stage(const std::string& path, std::string_view bytes) {
  const std::filesystem::path target(path);
  if (target.filename().empty()) throw InputError(path + ": expected a file name, got a folder");
  std::error_code ec;
  if (std::filesystem::is_directory(target, ec))
    throw InputError(path + ": is a folder, expected a file name");
  const std::filesystem::path folder = target.has_parent_path() ? target.parent_path() : ".";
  std::string pattern = (folder / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');

  auto tmp = std::make_unique<TempFile>();
  tmp->fd = ::mkstemp(name.data());
  if (tmp->fd < 0)
    throw InputError(path + ": cannot write in " + folder.string() + ": " + errno_text());
  tmp->path = name.data();
  ::fchmod(tmp->fd, default_mode());  // mkstemp makes 0600; outputs are ordinary files

  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(tmp->fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw RuntimeError(path + ": write failed: " + (n < 0 ? errno_text() : "no progress"));
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(tmp->fd) != 0) throw RuntimeError(path + ": flush to disk failed: " + errno_text());
  const int fd = tmp->fd;
  tmp->fd = -1;
  if (::close(fd) != 0) throw RuntimeError(path + ": close failed: " + errno_text());
  return tmp;
}

void commit(TempFile& tmp, const std::string& path) {
  if (::rename(tmp.path.c_str(), path.c_str()) != 0)
    throw RuntimeError(path + ": cannot replace: " + errno_text());
  tmp.renamed = true;
}

}  // namespace

void write_file_atomic(const std::string& path, std::string_view bytes) {
  const auto tmp = stage(path, bytes);
  commit(*tmp, path);
}

struct AtomicFileSet::Staged {
  std::unique_ptr<TempFile> file;
};

AtomicFileSet::AtomicFileSet() = default;
AtomicFileSet::~AtomicFileSet() = default;  // TempFile removes what was not renamed

void AtomicFileSet::add(const std::string& path, std::string_view bytes) {
  staged_.push_back(std::make_unique<Staged>(Staged{stage(path, bytes)}));
  paths_.push_back(path);
}

void AtomicFileSet::commit() {
  for (std::size_t i = 0; i < staged_.size(); ++i)
    ::sigcl::io::commit(*staged_[i]->file, paths_[i]);
}

void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& produce) {
  std::ostringstream out;
  produce(out);
  write_file_atomic(path, out.str());
}

}  // namespace sigcl::io
