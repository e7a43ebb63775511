#include <cairo.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <vector>

#include "host/common/error.h"
#include "host/io/atomic_file.h"
#include "host/io/input_file.h"
#include "host/render/outputs.h"
#include "host/render/painter.h"

extern char** environ;

namespace sigcl::render {
namespace {

namespace fs = std::filesystem;

// A private folder for ffmpeg's input audio and output video, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    const char* base = std::getenv("TMPDIR");
    std::string tmpl = std::string(base && *base ? base : "/tmp") + "/sigcl-render-XXXXXX";
    if (!mkdtemp(tmpl.data())) throw RuntimeError("cannot create a temporary folder: " + tmpl);
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const char* name) const { return (fs::path(path_) / name).string(); }

 private:
  std::string path_;
};

// SIGPIPE ignored while writing to ffmpeg, so its early exit is an error we report, not death.
class IgnoreSigpipe {
 public:
  IgnoreSigpipe() { sigaction_ok_ = sigaction(SIGPIPE, &ignore(), &old_) == 0; }
  ~IgnoreSigpipe() {
    if (sigaction_ok_) sigaction(SIGPIPE, &old_, nullptr);
  }
  IgnoreSigpipe(const IgnoreSigpipe&) = delete;
  IgnoreSigpipe& operator=(const IgnoreSigpipe&) = delete;

 private:
  static const struct sigaction& ignore() {
    static struct sigaction sa = [] {
      struct sigaction s {};
      s.sa_handler = SIG_IGN;
      return s;
    }();
    return sa;
  }
  struct sigaction old_ {};
  bool sigaction_ok_ = false;
};

// ffmpeg reading raw frames on its stdin; its messages go to a log file we quote on failure.
class Ffmpeg {
 public:
  Ffmpeg(const std::vector<std::string>& args, const std::string& log) : log_(log) {
    int fds[2];
    if (pipe(fds) != 0) throw RuntimeError("cannot create a pipe for ffmpeg");
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fds[0], 0);
    posix_spawn_file_actions_addclose(&fa, fds[1]);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int rc = posix_spawnp(&pid_, argv[0], &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    close(fds[0]);
    if (rc != 0) {
      close(fds[1]);
      throw RuntimeError(std::string("cannot run ") + argv[0] + " (" + std::strerror(rc) +
                         "): sigcl render encodes video with the ffmpeg program; install Debian's "
                         "ffmpeg (tools/install-deps.sh) or set SIGCL_FFMPEG to its path");
    }
    stdin_ = fds[1];
  }
  ~Ffmpeg() {
    if (stdin_ >= 0) close(stdin_);
    if (pid_ > 0) waitpid(pid_, nullptr, 0);
  }
  Ffmpeg(const Ffmpeg&) = delete;
  Ffmpeg& operator=(const Ffmpeg&) = delete;

  bool write(const unsigned char* data, std::size_t n) {
    while (n > 0) {
      const ssize_t k = ::write(stdin_, data, n);
      if (k < 0 && errno == EINTR) continue;
      if (k <= 0) return false;
      data += k;
      n -= static_cast<std::size_t>(k);
    }
    return true;
  }
  // Closes its input and waits; RuntimeError with the tail of its log when it failed.
  void finish() {
    close(stdin_);
    stdin_ = -1;
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::string text;
      try {
        text = io::read_input_file(log_, 1 << 20);
      } catch (const std::exception&) {
      }
      if (text.size() > 400) text = text.substr(text.size() - 400);
      throw RuntimeError("ffmpeg failed (status " + std::to_string(status) +
                         "): " + io::one_line(text));
    }
  }

 private:
  pid_t pid_ = -1;
  int stdin_ = -1;
  std::string log_;
};

std::string ffmpeg_program() {
  const char* env = std::getenv("SIGCL_FFMPEG");
  return env && *env ? env : "ffmpeg";
}

}  // namespace

std::string mp4_bytes(const Scene& s, const std::string& wav) {
  const TempDir tmp;
  const std::string video = tmp.file("render.mp4");
  // Input: raw frames on stdin, BGRA (cairo's ARGB32 in little-endian memory).
  const std::string size = std::to_string(kVideoWidth) + "x" + std::to_string(kVideoHeight);
  char rate[32];
  std::snprintf(rate, sizeof rate, "%g", s.fps);
  std::vector<std::string> args = {
      ffmpeg_program(), "-nostdin", "-hide_banner", "-loglevel", "error", "-f", "rawvideo",
      "-pix_fmt",       "bgra",     "-s",           size,        "-r",    rate, "-i",
      "pipe:0"};
  if (!wav.empty()) {
    const std::string audio = tmp.file("speech.wav");
    io::write_file_atomic(audio, wav);
    args.insert(args.end(),
                {"-i", audio, "-map", "0:v", "-map", "1:a", "-c:a", "aac", "-b:a", "128k"});
  }
  args.insert(args.end(), {"-c:v", "libx264", "-preset", "veryfast", "-crf", "20", "-pix_fmt",
                           "yuv420p", "-movflags", "+faststart", "-f", "mp4", video});
  const Canvas canvas(CAIRO_FORMAT_ARGB32, kVideoWidth, kVideoHeight);
  const int stride = cairo_image_surface_get_stride(canvas.surface());
  const Framing framing = fit_framing(s);
  const IgnoreSigpipe no_sigpipe;
  Ffmpeg ffmpeg(args, tmp.file("ffmpeg.log"));
  for (int t = 0; t < s.frames; ++t) {
    paint_frame(canvas.cr(), s, framing, t, kVideoWidth, kVideoHeight);
    cairo_surface_flush(canvas.surface());
    const unsigned char* data = cairo_image_surface_get_data(canvas.surface());
    bool ok = true;
    for (int y = 0; y < kVideoHeight && ok; ++y)
      ok = ffmpeg.write(data + static_cast<std::size_t>(y) * stride,
                        4 * static_cast<std::size_t>(kVideoWidth));
    if (!ok) break;  // ffmpeg exited; finish() reports why
  }
  ffmpeg.finish();
  return io::read_input_file(video);
}

}  // namespace sigcl::render
