#pragma once
// `duet run`: the closed loop of one scenario (SPEC §2, §5), wired from its parts:
//
//   every control period dt:
//     PhaseSequencer   phase switches (generators, bimanual on/off, mode, spring, grasp) at their
//                      start times; x_des, ẋ_des <- the phase's pose generators      Fig. 3(a)
//     ClosedLoop       faults, IK (Fig. 3(b)), stabilizer (Fig. 3(c)), plant → a CycleRecord
//     RunMetrics       the record into the summary's figures
//     FrameScheduler   frames due at the record's time (video, PNG frames, stills)
//     RunLog           every log_every-th record as a row of log.csv
//
// The results folder gets scenario.yaml (resolved), log.csv, summary.json. A run that fails or is
// interrupted (SIGINT, SIGTERM: the loop stops at the next cycle) still writes its log (flushed)
// and its summary.

#include <nlohmann/json.hpp>

#include <string>

#include "expect.hpp"
#include "frames.hpp"
#include "scenario.hpp"
#include "summary_figures.hpp"

namespace duet::app {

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

}  // namespace duet::app
