#pragma once
// MP4 video from rendered frames, encoded by the Debian `ffmpeg` program (docs/rendering.md).
//
// The writer starts `ffmpeg` as a child process (posix_spawnp, an argv array, no shell) and pipes
// raw rgb24 frames into its stdin. The file is H.264 (libx264; MPEG-4 part 2 if this ffmpeg has no
// libx264) in yuv420p, written as a fragmented MP4 (frag_keyframe+empty_moov+default_base_moof,
// a keyframe every second): every finished fragment is playable, so a run that is killed still
// leaves a video up to its last second. yuv420p halves the chroma resolution, so width and height
// must be even. ffmpeg's stderr goes to a log file the caller names (in the run folder).
//
// Errors: set-up problems throw (odd size -> duet::InputError; ffmpeg missing or not startable ->
// duet::RuntimeFailure, whose message says so; PNG frames do not need ffmpeg). Once running,
// nothing throws: write() and close() return a VideoStatus the caller logs. If ffmpeg dies, writes
// fail with EPIPE (SIGPIPE is ignored in this process while a writer exists, and reset to the
// default in the child), the writer turns into kEncoderFailed and later frames are dropped.

#include <sys/types.h>

#include <filesystem>
#include <string>

#include "duet/sim/render.hpp"

namespace duet::sim {

struct VideoOptions {
  std::filesystem::path output;   // the .mp4 file
  std::filesystem::path log;      // ffmpeg's stderr (created or truncated)
  int width = 0;                  // must be even
  int height = 0;                 // must be even
  double fps = 30.0;              // frames per second of the video (the simulated-time schedule)
  std::string program = "ffmpeg"; // the encoder program: a name looked up on PATH, or a path
  int crf = 20;                   // x264 quality (lower is better; 18-23 is visually lossless-ish)
};

struct VideoStatus {
  enum Code { kOk, kWrongFrameSize, kEncoderFailed, kEncoderExitedWithError, kClosed };
  Code code = kOk;
  std::string message;  // empty when kOk

  bool ok() const { return code == kOk; }
};

class VideoWriter {
 public:
  // Starts ffmpeg; throws as described above.
  explicit VideoWriter(const VideoOptions& options);
  ~VideoWriter();  // close() if the caller has not
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Hands one frame to ffmpeg (blocks while ffmpeg is behind). The frame must have the size the
  // writer was made with. After a failure every write returns the first failure again.
  VideoStatus write(const Frame& frame);

  // Ends the stream, waits for ffmpeg and reports its exit status. A second close() returns the
  // result of the first.
  VideoStatus close();

  long frames_written() const { return frames_written_; }
  const std::string& codec() const { return codec_; }  // "libx264" or "mpeg4"
  const VideoOptions& options() const { return options_; }
  pid_t encoder_pid() const { return pid_; }  // -1 once closed

 private:
  VideoOptions options_;
  std::string codec_;
  pid_t pid_ = -1;
  int fd_ = -1;  // write end of the pipe to ffmpeg's stdin
  long frames_written_ = 0;
  VideoStatus failure_;
  bool closed_ = false;
  VideoStatus close_status_;
};

// The H.264 encoder if `program -encoders` lists libx264, else MPEG-4 part 2 ("mpeg4"). Throws
// duet::RuntimeFailure if the program cannot be run. The answer is cached per program.
std::string choose_video_codec(const std::string& program);

}  // namespace duet::sim
