#pragma once
// `duet run`: the closed loop of one scenario (SPEC §2, §5).
//
//   every control period dt:
//     phase switches (generators, bimanual on/off, mode, spring) at their start times
//     x_des, ẋ_des  <- the phase's pose generators                        Fig. 3(a)
//     q̈_ref, q̇_ref, q_ref <- BimanualIK::step(x_des)                      Fig. 3(b)
//     τ <- stabilizer(q_ref, q̇_ref, q̈_ref; measured q, q̇)                Fig. 3(c)
//     other joints (wheels, head, hand, gripper): PD / velocity loops
//     plant: `substeps` MuJoCo steps with τ through the T-N curve
//     log row; running statistics
//
// The results folder gets scenario.yaml (resolved), log.csv, summary.json. A run that fails or is
// interrupted still writes its log (flushed) and its summary.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "scenario.hpp"

namespace duet::app {

struct RenderSettings {
  bool video = false;          // video.mp4 (H.264 yuv420p, fragmented MP4) by the ffmpeg program
  bool frames = false;         // frames/frame_NNNNNN.png
  std::vector<double> stills;  // simulated times of single PNG stills (still_<t>.png); ends the run
                               // after the last one
  std::string camera = "front";
  int width = 640, height = 480;
  double fps = 30.0;
  bool ghost = false;          // the IK reference posture as a translucent ghost
  std::string ffmpeg = "ffmpeg";
  bool any() const { return video || frames || !stills.empty(); }
};

struct RunOptions {
  std::string out_dir;     // empty: runs/<name>-<YYYYmmdd-HHMMSS>
  bool quiet = false;      // no progress line
  bool timing = true;      // wall-clock columns qp_solve_us, cycle_us in log.csv (off: the log is a
                           // function of scenario, seed and build alone, byte for byte)
  RenderSettings render;
};

struct RunResult {
  int exit_code = 0;  // SPEC §8
  std::string out_dir;
  nlohmann::json summary;
};

// Runs `scenario`. Set-up errors throw InputError; everything after set-up is reported through the
// summary and the exit code.
RunResult run_scenario(const Scenario& scenario, const RunOptions& options);

// The figures of summary.json an expect: line can name (numbers, booleans or lists of numbers; the
// object.* figures exist with an object, faults.* with faults). load_scenario refuses other names.
const std::vector<std::string>& summary_metrics();
// The node at a dotted path of a summary ("qp.solve_us.median"), or nullptr.
const nlohmann::json* find_figure(const nlohmann::json& summary, const std::string& path);

// Evaluates the scenario's expect: lines against a summary; writes summary["verdict"] and returns
// true when every line holds.
bool evaluate_expectations(const Scenario& scenario, nlohmann::json& summary);

}  // namespace duet::app
