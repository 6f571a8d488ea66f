#include "duet/sim/video.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <vector>

#include "duet/error.hpp"

extern char** environ;

namespace duet::sim {
namespace {

// Closes a file descriptor when it leaves scope unless released.
struct Fd {
  int fd = -1;
  explicit Fd(int f = -1) : fd(f) {}
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int release() {
    const int f = fd;
    fd = -1;
    return f;
  }
};

std::string errno_text(int err) { return std::strerror(err); }

std::string missing_program_message(const std::string& program, int err) {
  return "video: cannot run the encoder '" + program + "' (" + errno_text(err) +
         "); install the Debian package ffmpeg or run without video (PNG frames do not need it)";
}

// Starts `argv` (argv[0] looked up on PATH) with the given stdin/stdout/stderr, in a process group
// of its own (a Ctrl-C at the terminal reaches duet, which then ends the video itself) and with
// SIGPIPE back at its default. Returns the pid, or -errno if it could not be started.
pid_t spawn(const std::vector<std::string>& args, int in, int out, int err) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in, STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, out, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, err, STDERR_FILENO);

  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGPIPE);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETPGROUP);

  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, argv[0], &actions, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -rc;
}

// waitpid without EINTR; returns the raw status, or -1.
int wait_for(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return status;
}

std::string describe_exit(int status) {
  if (status < 0) return "could not be waited for";
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "was killed by signal " + std::to_string(WTERMSIG(status));
  return "ended with wait status " + std::to_string(status);
}

void ignore_sigpipe_once() {
  static std::once_flag once;
  std::call_once(once, [] { ::signal(SIGPIPE, SIG_IGN); });
}

}  // namespace

std::string choose_video_codec(const std::string& program) {
  static std::mutex mutex;
  static std::map<std::string, std::string> cache;
  std::lock_guard<std::mutex> lock(mutex);
  if (auto it = cache.find(program); it != cache.end()) return it->second;

  // `ffmpeg -hide_banner -encoders` prints one line per encoder: " V....D libx264  libx264 H.264 ..."
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw RuntimeFailure("video: pipe: " + errno_text(errno));
  Fd read_end(fds[0]);
  Fd write_end(fds[1]);
  Fd null(::open("/dev/null", O_RDWR | O_CLOEXEC));
  const pid_t pid = spawn({program, "-hide_banner", "-encoders"}, null.fd, write_end.fd, null.fd);
  if (pid < 0) throw RuntimeFailure(missing_program_message(program, int(-pid)));
  ::close(write_end.release());

  std::string listing;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(read_end.fd, buf, sizeof buf);
    if (n > 0) {
      listing.append(buf, std::size_t(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  const int status = wait_for(pid);
  if (status < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw RuntimeFailure("video: '" + program + " -encoders' " + describe_exit(status) +
                         "; install the Debian package ffmpeg or run without video");
  }
  const std::string codec = listing.find(" libx264 ") != std::string::npos ? "libx264" : "mpeg4";
  cache[program] = codec;
  return codec;
}

VideoWriter::VideoWriter(const VideoOptions& options) : options_(options) {
  // yuv420p stores chroma at half resolution in both directions
  if (options.width <= 0 || options.height <= 0 || options.width % 2 != 0 || options.height % 2 != 0) {
    throw InputError("video", "size",
                     "video size " + std::to_string(options.width) + "x" + std::to_string(options.height) +
                         " must be positive and even in both directions (H.264 yuv420p)");
  }
  if (!(options.fps > 0.0) || !std::isfinite(options.fps)) {
    throw InputError("video", "fps", "frames per second must be positive, got " + std::to_string(options.fps));
  }
  const std::filesystem::path folder = options.output.parent_path();
  if (!folder.empty() && !std::filesystem::is_directory(folder)) {
    throw RuntimeFailure("video: the folder of " + options.output.string() + " does not exist");
  }
  ignore_sigpipe_once();
  codec_ = choose_video_codec(options.program);

  Fd log(::open(options.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
  if (log.fd < 0) throw RuntimeFailure("video: cannot create the encoder log " + options.log.string() + ": " + errno_text(errno));
  Fd null(::open("/dev/null", O_RDWR | O_CLOEXEC));
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw RuntimeFailure("video: pipe: " + errno_text(errno));
  Fd read_end(fds[0]);
  Fd write_end(fds[1]);
  ::fcntl(write_end.fd, F_SETPIPE_SZ, 1 << 20);  // fewer wake-ups per frame; a smaller pipe also works

  char fps[32];
  std::snprintf(fps, sizeof fps, "%.6g", options.fps);
  const int gop = std::max(1, int(std::lround(options.fps)));  // a keyframe, so a fragment, each second
  std::vector<std::string> args = {options.program, "-hide_banner", "-nostdin", "-nostats", "-loglevel", "info",
                                   // input: raw rgb24 frames on stdin
                                   "-f", "rawvideo", "-pix_fmt", "rgb24",
                                   "-video_size", std::to_string(options.width) + "x" + std::to_string(options.height),
                                   "-framerate", fps, "-i", "pipe:0",
                                   // output: H.264 (or MPEG-4 part 2) yuv420p in a fragmented MP4
                                   "-an", "-c:v", codec_};
  if (codec_ == "libx264") {
    args.insert(args.end(), {"-preset", "veryfast", "-crf", std::to_string(options.crf)});
  } else {
    args.insert(args.end(), {"-q:v", "3"});
  }
  // each finished fragment goes to disk at once (-flush_packets 1), not when a 32 KiB buffer fills
  args.insert(args.end(), {"-g", std::to_string(gop), "-pix_fmt", "yuv420p", "-flush_packets", "1", "-movflags",
                           "frag_keyframe+empty_moov+default_base_moof", "-f", "mp4", "-y", options.output.string()});

  const pid_t pid = spawn(args, read_end.fd, null.fd, log.fd);
  if (pid < 0) throw RuntimeFailure(missing_program_message(options.program, int(-pid)));
  pid_ = pid;
  fd_ = write_end.release();
}

VideoWriter::~VideoWriter() { close(); }

VideoStatus VideoWriter::write(const Frame& frame) {
  if (closed_) return {VideoStatus::kClosed, "video: write after close"};
  if (!failure_.ok()) return failure_;
  if (frame.width != options_.width || frame.height != options_.height ||
      frame.rgb.size() != std::size_t(frame.width) * frame.height * 3) {
    return {VideoStatus::kWrongFrameSize, "video: frame " + std::to_string(frame.width) + "x" +
                                              std::to_string(frame.height) + " given to a " +
                                              std::to_string(options_.width) + "x" +
                                              std::to_string(options_.height) + " video"};
  }
  const std::uint8_t* p = frame.rgb.data();
  std::size_t left = frame.rgb.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n > 0) {
      p += n;
      left -= std::size_t(n);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      const int err = n < 0 ? errno : EIO;
      failure_ = {VideoStatus::kEncoderFailed, "video: the encoder stopped taking frames after " +
                                                   std::to_string(frames_written_) + " (" + errno_text(err) +
                                                   "); see " + options_.log.string()};
      return failure_;
    }
  }
  ++frames_written_;
  return {};
}

VideoStatus VideoWriter::close() {
  if (closed_) return close_status_;
  closed_ = true;
  if (fd_ >= 0) ::close(fd_);  // end of stream: ffmpeg writes the last fragment and exits
  fd_ = -1;
  const int status = pid_ > 0 ? wait_for(pid_) : -1;
  pid_ = -1;
  const bool exited_ok = status >= 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!failure_.ok()) {
    close_status_ = failure_;
    close_status_.message += "; ffmpeg " + describe_exit(status);
  } else if (!exited_ok) {
    close_status_ = {VideoStatus::kEncoderExitedWithError,
                     "video: ffmpeg " + describe_exit(status) + " after " + std::to_string(frames_written_) +
                         " frames; see " + options_.log.string()};
  }
  return close_status_;
}

}  // namespace duet::sim
