// The frame scheduler on its own: frames at k / fps of simulated time (duration × fps of them),
// stills at their times in any order, the end of a stills-only run once the last is taken.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "expect.hpp"
#include "frames.hpp"
#include "robot_setup.hpp"
#include "scenario.hpp"

namespace duet::app {
namespace {

namespace fs = std::filesystem;

class Frames : public ::testing::Test {
 protected:
  void SetUp() override {
    unsetenv("DISPLAY");
    out_ = fs::temp_directory_path() / ("duet_frames_test_" + std::to_string(::getpid()));
    fs::remove_all(out_);
    fs::create_directories(out_);
    settings_.width = 160;
    settings_.height = 120;
    settings_.fps = 10.0;
  }
  void TearDown() override { fs::remove_all(out_); }
  // records at t = k dt, k = 0 ... t_end / dt, as a run hands them over
  void feed(FrameScheduler& frames, double t_end, double dt = 0.01) {
    CycleRecord r;
    for (int k = 0; k * dt <= t_end + 1e-12; ++k) {
      r.t = k * dt;
      frames.due(r);
    }
  }
  const Scenario s_ = load_scenario(DUET_SOURCE_DIR "/scenarios/e1_tracking_constrained.yaml");
  RobotSetup robot_ = RobotSetup::load(s_.urdf, s_.mjcf, s_.home);
  RenderSettings settings_;
  fs::path out_;
};

std::size_t files_in(const fs::path& dir) {
  std::size_t n = 0;
  if (fs::exists(dir))
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

TEST_F(Frames, DrawsDurationTimesFpsFramesAndEveryStill) {
  settings_.frames = true;
  settings_.stills = {0.55, 0.25};
  FrameScheduler frames(settings_, out_, robot_.plant, robot_.qp_set, 1.0, true);
  EXPECT_EQ(frames.frames_total(), 10);
  feed(frames, 0.35);
  EXPECT_EQ(frames.frames_done(), 4);  // t = 0, 0.1, 0.2, 0.3
  EXPECT_TRUE(fs::exists(out_ / "still_0.250.png"));
  EXPECT_FALSE(fs::exists(out_ / "still_0.550.png"));
  feed(frames, 1.0);  // the same times again draw nothing twice
  EXPECT_EQ(frames.frames_done(), 10);
  EXPECT_EQ(files_in(out_ / "frames"), 10u);
  EXPECT_TRUE(fs::exists(out_ / "still_0.550.png"));
  EXPECT_FALSE(frames.done());  // frames are on: the run goes to its end
  nlohmann::json summary;
  frames.write_summary(summary);
  EXPECT_EQ(summary["render"]["frames"], 10);
  EXPECT_TRUE(summary["render"]["error"].is_null());
  EXPECT_TRUE(summary["render"]["video"].is_null());
}

TEST_F(Frames, AStillsOnlyRunIsDoneAfterTheLastStill) {
  settings_.stills = {0.3};
  FrameScheduler frames(settings_, out_, robot_.plant, robot_.qp_set, 1.0, true);
  EXPECT_EQ(frames.frames_total(), 0);
  feed(frames, 0.29);
  EXPECT_FALSE(frames.done());
  feed(frames, 0.3);
  EXPECT_TRUE(frames.done());
  EXPECT_EQ(frames.frames_done(), 0);
  EXPECT_TRUE(fs::exists(out_ / "still_0.300.png"));
}

TEST_F(Frames, NothingIsMadeWithoutRendering) {
  FrameScheduler frames(settings_, out_, robot_.plant, robot_.qp_set, 1.0, true);
  feed(frames, 0.5);
  nlohmann::json summary = nlohmann::json::object();
  frames.write_summary(summary);
  EXPECT_TRUE(summary.empty());
  EXPECT_FALSE(frames.done());
  EXPECT_EQ(files_in(out_), 0u);
}

}  // namespace
}  // namespace duet::app
