// The ffmpeg video writer and the PNG frames: what ffprobe reads back, and how failures surface.

#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "duet/error.hpp"
#include "duet/sim/png.hpp"
#include "duet/sim/video.hpp"
#include "render_fixture.hpp"

namespace duet::sim::test {
namespace {

namespace fs = std::filesystem;

fs::path fresh_folder(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("duet_video_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// stdout of ffprobe on `file` with the given query (test helper: fixed arguments, quoted path)
std::string ffprobe(const fs::path& file, const std::string& query) {
  const std::string command = "ffprobe -v error -select_streams v:0 " + query + " -of default=nw=1:nk=1 '" +
                              file.string() + "' 2>/dev/null";
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return "";
  std::string out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, pipe)) out += buf;
  ::pclose(pipe);
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

long frames_in(const fs::path& file) {
  const std::string n = ffprobe(file, "-count_frames -show_entries stream=nb_read_frames");
  return n.empty() ? -1 : std::stol(n);
}

// A synthetic frame whose content changes with i (a moving bar on a gradient).
Frame test_frame(int width, int height, int i) {
  Frame f;
  f.width = width;
  f.height = height;
  f.rgb.resize(std::size_t(width) * height * 3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      std::uint8_t* p = f.rgb.data() + 3 * (std::size_t(y) * width + x);
      const bool bar = (x + 2 * i) % width < 8;
      p[0] = std::uint8_t(bar ? 255 : x * 255 / width);
      p[1] = std::uint8_t(y * 255 / height);
      p[2] = std::uint8_t(bar ? 0 : 128);
    }
  return f;
}

TEST(VideoWriter, VideoOfNFramesHasNFramesOfH264Yuv420p) {
  const fs::path dir = fresh_folder("count");
  constexpr int kFrames = 37;
  VideoWriter video({.output = dir / "run.mp4", .log = dir / "ffmpeg.log", .width = 96, .height = 64, .fps = 25});
  for (int i = 0; i < kFrames; ++i) ASSERT_TRUE(video.write(test_frame(96, 64, i)).ok());
  const VideoStatus closed = video.close();
  ASSERT_TRUE(closed.ok()) << closed.message;
  EXPECT_EQ(video.frames_written(), kFrames);

  EXPECT_EQ(frames_in(dir / "run.mp4"), kFrames);
  EXPECT_EQ(ffprobe(dir / "run.mp4", "-show_entries stream=pix_fmt"), "yuv420p");
  EXPECT_EQ(ffprobe(dir / "run.mp4", "-show_entries stream=width,height"), "96\n64");
  EXPECT_EQ(ffprobe(dir / "run.mp4", "-show_entries stream=codec_name"), video.codec() == "libx264" ? "h264" : "mpeg4");
  EXPECT_TRUE(fs::exists(dir / "ffmpeg.log"));
}

TEST(VideoWriter, RenderedFramesMakeAVideo) {
  ::unsetenv("DISPLAY");
  ModelPtr model = load_model_from_string(kSceneXml);
  ASSERT_TRUE(model);
  DataPtr data(mj_makeData(model.get()));
  Renderer renderer(model.get(), {.width = 160, .height = 120, .camera = CameraView::named("front")});
  const fs::path dir = fresh_folder("rendered");
  VideoWriter video({.output = dir / "run.mp4", .log = dir / "ffmpeg.log", .width = 160, .height = 120, .fps = 30});
  // 0.5 s of simulated time, one frame each 1/30 s of it
  const int steps_per_frame = int(std::lround(1.0 / 30.0 / model->opt.timestep));
  for (int frame = 0; frame < 15; ++frame) {
    for (int s = 0; s < steps_per_frame; ++s) mj_step(model.get(), data.get());
    ASSERT_TRUE(video.write(renderer.render(model.get(), data.get())).ok());
  }
  ASSERT_TRUE(video.close().ok());
  EXPECT_EQ(frames_in(dir / "run.mp4"), 15);
}

TEST(VideoWriter, OddSizeIsRejectedNamingTheSize) {
  const fs::path dir = fresh_folder("odd");
  try {
    VideoWriter video({.output = dir / "run.mp4", .log = dir / "ffmpeg.log", .width = 97, .height = 64});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("97x64"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("even"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "run.mp4"));
}

TEST(VideoWriter, MissingEncoderIsAClearErrorAndPngFramesStillWork) {
  const fs::path dir = fresh_folder("missing");
  try {
    VideoWriter video({.output = dir / "run.mp4", .log = dir / "ffmpeg.log", .width = 96, .height = 64,
                       .program = "/nonexistent/ffmpeg"});
    FAIL() << "no error";
  } catch (const RuntimeFailure& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/nonexistent/ffmpeg"), std::string::npos) << what;
    EXPECT_NE(what.find("No such file"), std::string::npos) << what;
    EXPECT_NE(what.find("PNG"), std::string::npos) << what;
  }
  PngSequence pngs(dir / "frames");
  EXPECT_TRUE(pngs.write(test_frame(96, 64, 0)).ok);
  EXPECT_TRUE(fs::exists(dir / "frames" / "frame_000000.png"));
}

TEST(VideoWriter, EncoderThatStopsReadingTurnsIntoAStatus) {
  // /bin/true takes any arguments, reads nothing and exits 0: the pipe breaks (EPIPE, no SIGPIPE)
  const fs::path dir = fresh_folder("gone");
  VideoWriter video({.output = dir / "run.mp4", .log = dir / "ffmpeg.log", .width = 320, .height = 240,
                     .program = "/bin/true"});
  const Frame frame = test_frame(320, 240, 0);
  VideoStatus status;
  for (int i = 0; i < 100 && status.ok(); ++i) status = video.write(frame);  // > the 1 MiB pipe
  EXPECT_EQ(status.code, VideoStatus::kEncoderFailed);
  EXPECT_NE(status.message.find("Broken pipe"), std::string::npos) << status.message;
  EXPECT_EQ(video.write(frame).code, VideoStatus::kEncoderFailed);  // sticky
  const VideoStatus closed = video.close();
  EXPECT_EQ(closed.code, VideoStatus::kEncoderFailed);
  EXPECT_NE(closed.message.find("exited with status 0"), std::string::npos) << closed.message;
  EXPECT_EQ(video.write(frame).code, VideoStatus::kClosed);
}

TEST(VideoWriter, WrongFrameSizeIsReportedAndNotWritten) {
  const fs::path dir = fresh_folder("wrongsize");
  VideoWriter video({.output = dir / "run.mp4", .log = dir / "ffmpeg.log", .width = 96, .height = 64});
  EXPECT_EQ(video.write(test_frame(64, 64, 0)).code, VideoStatus::kWrongFrameSize);
  EXPECT_TRUE(video.write(test_frame(96, 64, 0)).ok());
  EXPECT_TRUE(video.close().ok());
  EXPECT_EQ(frames_in(dir / "run.mp4"), 1);
}

TEST(VideoWriter, KilledEncoderLeavesAPlayableFileUpToItsLastFragment) {
  const fs::path dir = fresh_folder("killed");
  VideoWriter video({.output = dir / "run.mp4", .log = dir / "ffmpeg.log", .width = 96, .height = 64, .fps = 10});
  // 4 s at 10 fps: a keyframe, so a fragment, every 10 frames
  for (int i = 0; i < 40; ++i) ASSERT_TRUE(video.write(test_frame(96, 64, i)).ok());
  // wait (bounded) until ffmpeg has finished at least two fragments, then kill it mid-stream
  long readable = 0;
  for (int tries = 0; tries < 150 && readable < 20; ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    readable = frames_in(dir / "run.mp4");
  }
  ASSERT_GE(readable, 20) << "ffmpeg wrote no fragments in 30 s";
  ASSERT_GT(video.encoder_pid(), 0);
  ::kill(video.encoder_pid(), SIGKILL);
  const VideoStatus closed = video.close();
  EXPECT_EQ(closed.code, VideoStatus::kEncoderExitedWithError);
  EXPECT_NE(closed.message.find("killed by signal 9"), std::string::npos) << closed.message;
  // the file still plays: whole fragments of 10 frames
  const long frames = frames_in(dir / "run.mp4");
  EXPECT_GE(frames, 20);
  EXPECT_EQ(frames % 10, 0);
}

TEST(Png, FileRoundTripKeepsEveryPixel) {
  const fs::path dir = fresh_folder("png");
  const Frame frame = test_frame(75, 41, 3);  // odd sizes are fine for PNG
  ASSERT_TRUE(write_png(dir / "one.png", frame).ok);
  const Frame back = read_png(dir / "one.png");
  EXPECT_EQ(back.width, 75);
  EXPECT_EQ(back.height, 41);
  EXPECT_TRUE(back.rgb == frame.rgb);
}

TEST(Png, SequenceNumbersFramesFromItsFirstIndex) {
  const fs::path dir = fresh_folder("sequence");
  PngSequence pngs(dir / "frames", 122);
  EXPECT_EQ(pngs.next_path().filename(), "frame_000122.png");
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(pngs.write(test_frame(16, 8, i)).ok);
  EXPECT_EQ(pngs.frames_written(), 3);
  EXPECT_TRUE(fs::exists(dir / "frames" / "frame_000123.png"));
  EXPECT_TRUE(read_png(dir / "frames" / "frame_000124.png").rgb == test_frame(16, 8, 2).rgb);
  EXPECT_FALSE(fs::exists(dir / "frames" / "frame_000125.png"));
}

TEST(Png, UnreadableFileIsAnInputErrorNamingIt) {
  const fs::path dir = fresh_folder("badpng");
  std::ofstream(dir / "bad.png") << "not a png";
  try {
    read_png(dir / "bad.png");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.png"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace duet::sim::test
