// duet compare SCENARIO... [--methods m1,m2] [--set KEY=VALUE] --out DIR
//
// Every scenario with every method (ik.method), each run a `duet run` of this executable in its own
// process, as many at a time as --jobs (default: the cores). Each run writes its folder
// DIR/runs/<scenario>/<method>/ (log.csv without timing columns, every log.every-th cycle: 10 unless
// a --set gives it). From the runs' summary.json: DIR/comparison.csv, comparison.json and
// comparison.md, one row per run (docs/comparison.md). The rows are a function of the scenarios, the
// methods, the overrides and the build, byte for byte, except the timing columns (qp_solve_*_us,
// named under "timing_columns" in comparison.json).
//
// Exit code: 0 when every run finished (an `expect:` line that fails is a row's finding, not the
// comparison's), 2 for bad input (any scenario × method that does not load), 3 when a run did not
// finish (its row says so) or a file could not be written.

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "duet/error.hpp"
#include "expect.hpp"
#include "scenario.hpp"
#include "settings_table.hpp"
#include "table_cells.hpp"

extern char** environ;

namespace duet::app {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

struct Run {
  std::string scenario_file, scenario, method;
  fs::path dir;
  int exit_code = -1;  // of `duet run`; -1 it did not finish
};

// the axes of the max |error| / tolerance columns
const std::vector<std::string> kAxes{"x", "y", "z", "rx", "ry", "rz"};

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> v;
  std::istringstream in(s);
  for (std::string x; std::getline(in, x, ',');)
    if (!x.empty()) v.push_back(x);
  return v;
}

std::string self_exe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find this executable (/proc/self/exe): " + ec.message());
  return p.string();
}

// `duet run` of one scenario × method in a child process; its pid
pid_t spawn_run(const std::string& exe, const Run& run, const std::vector<std::string>& sets) {
  std::vector<std::string> args{exe, "run", run.scenario_file, "--out", run.dir.string(), "--quiet", "--no-timing",
                                "--set", "log.every=10"};
  for (const std::string& s : sets) args.insert(args.end(), {"--set", s});
  args.insert(args.end(), {"--set", "ik.method=" + run.method});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string log = (run.dir / "run.stderr").string();
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int err = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0) throw std::runtime_error("cannot start " + exe + ": " + std::strerror(err));
  return pid;
}

// runs them all, at most `jobs` at a time
void run_all(std::vector<Run>& runs, const std::vector<std::string>& sets, int jobs) {
  const std::string exe = self_exe();
  std::vector<std::pair<pid_t, size_t>> running;
  size_t next = 0;
  while (next < runs.size() || !running.empty()) {
    while (next < runs.size() && static_cast<int>(running.size()) < jobs) {
      fs::create_directories(runs[next].dir);
      running.emplace_back(spawn_run(exe, runs[next], sets), next);
      ++next;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) throw std::runtime_error("waitpid failed");
    for (auto it = running.begin(); it != running.end(); ++it) {
      if (it->first != pid) continue;
      Run& r = runs[it->second];
      r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      std::fprintf(stderr, "  %s / %s: exit %d\n", r.scenario.c_str(), r.method.c_str(), r.exit_code);
      running.erase(it);
      break;
    }
  }
}

// one row: the figures of a run's summary.json (null when the run wrote none)
json row_of(const Run& r) {
  json row{{"scenario", r.scenario}, {"method", r.method}, {"exit_code", r.exit_code}};
  std::ifstream in(r.dir / "summary.json");
  json s;
  if (!in || (s = json::parse(in, nullptr, false)).is_discarded() || !s.contains("cycles")) {
    row["finished"] = false;
    return row;
  }
  row["finished"] = r.exit_code == 0 || r.exit_code == 1;
  row["expect_pass"] = r.exit_code == 0;
  row["samples"] = s["cycles"];
  row["outside_band_reference"] = s["samples_outside_band"]["reference"];
  row["outside_band_plant"] = s["samples_outside_band"]["plant"];
  for (const char* where : {"reference", "plant"}) {
    for (size_t i = 0; i < kAxes.size(); ++i) {
      const double e = s["relative_error"][where]["max_abs"][i], tol = s["tolerance"][i];
      row[std::string("max_err_over_tol_") + where + "_" + kAxes[i]] = e / tol;
    }
  }
  row["primary_rms_position_m"] = s["tracking"]["primary_rms_position"];
  row["joint_limit_violation_plant_rad"] = s["joint_limits"]["max_violation_plant"];
  row["tn_saturated_cycles_plant"] = s["stabilizer"]["saturated_cycles"];
  row["relaxed_cycles"] = s["qp"]["relaxed_cycles"];
  row["held_cycles"] = s["qp"]["held_cycles"];
  row["qp_solve_median_us"] = s["qp"]["solve_us"]["median"];
  row["qp_solve_p99_us"] = s["qp"]["solve_us"]["p99"];
  return row;
}

std::vector<std::string> columns() {
  std::vector<std::string> c{"scenario", "method", "exit_code", "finished", "expect_pass", "samples",
                             "outside_band_reference", "outside_band_plant"};
  for (const char* where : {"reference", "plant"})
    for (const std::string& a : kAxes) c.push_back(std::string("max_err_over_tol_") + where + "_" + a);
  c.insert(c.end(), {"primary_rms_position_m", "joint_limit_violation_plant_rad", "tn_saturated_cycles_plant",
                     "relaxed_cycles", "held_cycles", "qp_solve_median_us", "qp_solve_p99_us"});
  return c;
}

void write_outputs(const fs::path& out, const std::vector<json>& rows) {
  const std::vector<std::string> cols = columns();
  std::ofstream csv(out / "comparison.csv"), md(out / "comparison.md");
  std::string head, rule;
  for (size_t i = 0; i < cols.size(); ++i) {
    csv << (i ? "," : "") << cols[i];
    head += "| " + cols[i] + " ";
    rule += "|---";
  }
  csv << "\n";
  md << head << "|\n" << rule << "|\n";
  for (const json& r : rows) {
    for (size_t i = 0; i < cols.size(); ++i) {
      const std::string c = r.contains(cols[i]) ? table_cell(r[cols[i]]) : "";
      csv << (i ? "," : "") << c;
      md << "| " << c << " ";
    }
    csv << "\n";
    md << "|\n";
  }
  json j{{"columns", cols}, {"timing_columns", {"qp_solve_median_us", "qp_solve_p99_us"}}, {"runs", rows}};
  std::ofstream(out / "comparison.json") << j.dump(2) << "\n";
  if (!csv || !md) throw std::runtime_error("cannot write " + (out / "comparison.csv").string());
}

}  // namespace

void add_compare_commands(Commands& c) {
  struct Args {
    std::vector<std::string> scenarios, sets;
    std::string methods = "constrained,weighted,nullspace,velocity_box,hierarchical", out;
    int jobs = 0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = c.root.add_subcommand("compare", "Run scenarios with several bimanual methods and tabulate them");
  cmd->add_option("scenarios", args->scenarios, "Scenario files (YAML)")->required();
  cmd->add_option("--methods", args->methods, "Comma-separated ik.method values")->capture_default_str();
  cmd->add_option("--set", args->sets, "Override a key of every run: KEY=VALUE; repeatable")->allow_extra_args(false);
  cmd->add_option("--out", args->out, "Results folder")->required();
  cmd->add_option("--jobs", args->jobs, "Runs at a time (default: the cores)")->check(CLI::Range(1, 256));
  cmd->callback([args, &c] {
    const std::vector<std::string> methods = split_list(args->methods);
    if (methods.empty()) throw InputError("--methods", "", "no method given");
    for (const std::string& m : methods) {
      bool known = false;
      for (const auto& [name, value] : method_names()) known = known || m == name;
      if (!known) throw InputError("--methods " + args->methods, "", "'" + m + "' is not an ik.method");
    }
    // every run's scenario loads before any runs (bad input: exit 2, nothing run)
    std::vector<Run> runs;
    for (const std::string& file : args->scenarios) {
      for (const std::string& m : methods) {
        std::vector<std::string> sets = args->sets;
        sets.push_back("ik.method=" + m);
        const Scenario s = load_scenario(file, sets);
        for (const Run& r : runs)
          if (r.scenario == s.name && r.method == m)
            throw InputError(file, "name", "'" + s.name + "' is also the name of " + r.scenario_file +
                                               " (or a method is given twice): each run needs its own folder");
        runs.push_back({file, s.name, m, fs::path(args->out) / "runs" / s.name / m});
      }
    }
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    std::fprintf(stderr, "duet compare: %zu runs, %d at a time\n", runs.size(), args->jobs > 0 ? args->jobs : cores);
    run_all(runs, args->sets, args->jobs > 0 ? args->jobs : cores);
    std::vector<json> rows;
    bool all_finished = true;
    for (const Run& r : runs) {
      rows.push_back(row_of(r));
      all_finished = all_finished && rows.back()["finished"].get<bool>();
    }
    write_outputs(args->out, rows);
    std::fprintf(stderr, "duet compare: %s\n", (fs::path(args->out) / "comparison.csv").c_str());
    c.exit_code = all_finished ? kExitOk : kExitRuntimeFailure;
  });
}

}  // namespace duet::app
