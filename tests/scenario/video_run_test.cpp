// A run with --video / --frames, headless: the video has duration × fps frames (ffprobe), the frames
// show the robot and the purple desired-pose markers, and two runs give identical frames.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "duet/sim/png.hpp"

namespace duet::app {
namespace {

namespace fs = std::filesystem;

int run(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class VideoRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    unsetenv("DISPLAY");
    // one folder per process: CTest runs each test of this suite in its own process, in parallel
    root_ = fs::temp_directory_path() / ("duet_video_run_test_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    for (const char* name : {"a", "b"}) {
      const std::string cmd = std::string(DUET_BINARY) + " run " + DUET_SOURCE_DIR +
                              "/scenarios/e1_tracking_constrained.yaml --set duration=4 --quiet --video --frames"
                              " --fps 5 --width 640 --height 480 --out " + (root_ / name).string() + " 2>/dev/null";
      status_ = std::max(status_, run(cmd));
    }
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static inline fs::path root_;
  static inline int status_ = 0;
};

TEST_F(VideoRun, VideoHasDurationTimesFpsFrames) {
  ASSERT_EQ(status_, 0);
  const fs::path video = root_ / "a" / "video.mp4";
  ASSERT_TRUE(fs::exists(video));
  const fs::path count = root_ / "count.txt";
  ASSERT_EQ(run("ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 " +
                video.string() + " > " + count.string()),
            0);
  EXPECT_EQ(std::stoi(read_all(count)), 20);  // 4 s × 5 fps
  const auto summary = nlohmann::json::parse(read_all(root_ / "a" / "summary.json"));
  EXPECT_EQ(summary["render"]["frames"].get<int>(), 20);
  EXPECT_TRUE(summary["render"]["error"].is_null());
}

TEST_F(VideoRun, FramesShowTheRobotAndThePurpleMarkers) {
  ASSERT_EQ(status_, 0);
  const sim::Frame f = sim::read_png(root_ / "a" / "frames" / sim::frame_file_name(10));
  ASSERT_EQ(f.width, 640);
  long purple = 0, distinct_rows = 0;
  for (int y = 0; y < f.height; ++y) {
    const std::uint8_t* first = f.pixel(0, y);
    bool varies = false;
    for (int x = 0; x < f.width; ++x) {
      const std::uint8_t* p = f.pixel(x, y);
      // the marker colour (0.6, 0.2, 0.8) blended at alpha 0.8: red and blue well above green
      if (p[2] > 120 && p[0] > 90 && p[1] < 0.6 * p[0] && p[1] < 0.5 * p[2]) ++purple;
      varies = varies || std::abs(p[0] - first[0]) + std::abs(p[1] - first[1]) + std::abs(p[2] - first[2]) > 30;
    }
    distinct_rows += varies;
  }
  EXPECT_GT(purple, 10) << "no marker-coloured pixels";
  EXPECT_GT(distinct_rows, f.height / 2) << "the frame looks blank";
}

TEST_F(VideoRun, TwoRunsGiveIdenticalFrames) {
  ASSERT_EQ(status_, 0);
  for (int i : {0, 7, 19}) {
    const std::string a = read_all(root_ / "a" / "frames" / sim::frame_file_name(i));
    const std::string b = read_all(root_ / "b" / "frames" / sim::frame_file_name(i));
    ASSERT_FALSE(a.empty());
    EXPECT_EQ(std::hash<std::string>{}(a), std::hash<std::string>{}(b)) << "frame " << i;
  }
}

}  // namespace
}  // namespace duet::app
