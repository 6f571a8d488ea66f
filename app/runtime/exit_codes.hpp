#pragma once
// The exit codes of `duet` (SPEC §8): 0 success, 1 an expect: line failed, 2 bad usage or bad
// input, 3 a run-time failure, 130 / 143 interrupted by SIGINT / SIGTERM after finalising outputs.
// run_scenario writes its code into the summary; the command line (app/cli/) returns them.

namespace duet::app {

enum ExitCode : int {
  kExitOk = 0,
  kExitExpectFailed = 1,
  kExitBadInput = 2,
  kExitRuntimeFailure = 3,
  kExitSigint = 130,
  kExitSigterm = 143,
};

}  // namespace duet::app
