#pragma once
// `duet sweep`: a matrix of runs of one scenario (docs/sweeps.md).
//
//   sweep file (sweeps/*.yaml)  a base scenario, overrides of every run, axes of `--set`
//                               overrides (their grid product), the figures to collect
//   plan                        the file read and every run's scenario loaded (bad input: exit 2
//                               before anything is written) -> DIR/runs.jsonl, one line per run,
//                               and DIR/sweep.json's plan part
//   run-one DIR ID              manifest line ID run as `duet run` runs it, into its own folder
//   backends                    GNU parallel (local, --sshloginfile) and Slurm job arrays call
//                               run-one and nothing else
//
// A run is complete when its folder holds a summary.json of a run that was not interrupted; the
// backends' resume reruns exactly the runs that are not (interrupted, killed, never started).

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace duet::app {

// one `--set KEY=VALUE` of a run, and where the sweep file gave it
struct SweepOverride {
  std::string assignment;  // KEY=VALUE
  std::string where;       // sweep file:line:column
  std::string path;        // the sweep file's key (e.g. axes.1.values.2)
};

// one value of an axis: its label in the tables and maps, and the overrides it sets
struct AxisValue {
  std::string label;
  std::vector<SweepOverride> overrides;
};

struct SweepAxis {
  std::string name;
  std::vector<AxisValue> values;
};

struct SweepFile {
  std::string file;       // as given
  std::string name, description;
  std::string scenario;   // absolute path of the base scenario (what the manifest names)
  std::string scenario_shown;  // the same as found from the working directory (what messages name)
  std::string scenario_where;
  std::vector<SweepOverride> set;  // every run's
  std::vector<SweepAxis> axes;     // grid product, the first axis slowest
  std::vector<std::string> figures;  // dotted summary.json paths collected as columns
  std::string map_x, map_y;          // the heat map's axes (names); empty: the first two axes
  bool timing = false;               // the log's wall-clock columns (off: logs byte for byte)
};

// one line of runs.jsonl
struct PlannedRun {
  int id = 0;
  std::string scenario;                // absolute path
  std::vector<std::string> overrides;  // KEY=VALUE, in order: the sweep's set, then the axes'
  std::vector<std::string> labels;     // one per axis
  std::uint64_t seed = 0;              // the resolved scenario's
  std::string out;                     // folder, relative to the sweep's DIR
};

// Reads `path` strictly (unknown or duplicate keys, empty axes: InputError at file:line:column, key).
SweepFile read_sweep(const std::string& path);

// Every run of the grid, each scenario loaded with its overrides; an override the scenario refuses
// throws InputError at the sweep file's line of that override, naming its key and the scenario's
// own message.
std::vector<PlannedRun> plan_sweep(const SweepFile& sweep);

// DIR/runs.jsonl and DIR/plan.json (the sweep's axes, figures, map axes, timing); DIR created here.
void write_plan(const std::filesystem::path& dir, const SweepFile& sweep, const std::vector<PlannedRun>& runs);

struct Plan {
  std::filesystem::path dir;
  nlohmann::json meta;  // plan.json
  std::vector<PlannedRun> runs;
};
// Reads DIR/plan.json and DIR/runs.jsonl (InputError when DIR holds no plan).
Plan read_plan(const std::filesystem::path& dir);

// What a run's folder says.
enum class RunState { NotRun, Incomplete /* a log, no summary */, Interrupted, Complete };
struct RunStatus {
  RunState state = RunState::NotRun;
  int exit_code = -1;  // the summary's, when there is one
  nlohmann::json summary;
};
RunStatus run_status(const Plan& plan, const PlannedRun& run);
const char* state_name(RunState s);

// ids as Slurm's --array takes them: "0-3,7,9-11"
std::string id_ranges(const std::vector<int>& ids);

}  // namespace duet::app

namespace duet::app {

// Runs `args` (args[0] looked up in PATH), waits; its exit code (128 + signal when killed). With
// `out`, its stdout is captured there. SIGINT / SIGTERM that reach duet meanwhile are passed on to
// the child, which is waited for; child_signal() is the last such signal of the last spawn_wait (0: none).
int spawn_wait(const std::vector<std::string>& args, std::string* out = nullptr);
int child_signal();

// DIR/sweep.csv, DIR/sweep.json (one row per run: axes, state, verdict, figures) and, unless
// `maps` is false, the maps (scripts/plot_sweep.py). Returns the number of runs not complete.
int collect_sweep(const Plan& plan, bool maps);

}  // namespace duet::app
