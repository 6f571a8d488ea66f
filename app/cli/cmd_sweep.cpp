// duet sweep plan | run-one | parallel | slurm | status | collect (docs/sweeps.md)
//
// Exit codes: 2 bad input (a sweep file, a plan folder, an option), before anything runs or is
// written; run-one: 0 when its run is complete (passed or not: the verdict is the run's finding,
// in its summary), else the run's own code (130 / 143 interrupted); parallel and status: 0 when
// every run is complete, 3 when some are not; parallel 130 / 143 when it was interrupted (its runs
// stopped, each writing its interrupted summary).

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "commands.hpp"
#include "duet/error.hpp"
#include "expect.hpp"
#include "run.hpp"
#include "sweep.hpp"

extern char** environ;

namespace duet::app {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// while duet waits on a child (parallel, sbatch, python), SIGINT / SIGTERM sent to duet alone go on
// to the child, and duet waits for it to finish (parallel then stops its runs, which write their
// interrupted summaries) instead of leaving it orphaned
volatile std::sig_atomic_t g_child = 0;
volatile std::sig_atomic_t g_child_signal = 0;
extern "C" void forward_signal(int sig) {
  g_child_signal = sig;
  if (g_child > 0) kill(static_cast<pid_t>(g_child), sig);
}

class ForwardSignals {
 public:
  ForwardSignals() {
    struct sigaction sa {};
    sa.sa_handler = forward_signal;
    sa.sa_flags = SA_RESTART;  // the reads of the child's output and waitpid go on
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~ForwardSignals() {
    g_child = 0;
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  ForwardSignals(const ForwardSignals&) = delete;
  ForwardSignals& operator=(const ForwardSignals&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

}  // namespace

int child_signal() { return g_child_signal; }

int spawn_wait(const std::vector<std::string>& args, std::string* out) {
  std::vector<char*> argv;
  std::vector<std::string> copy = args;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  int fds[2] = {-1, -1};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (out) {
    if (pipe(fds) != 0) throw RuntimeFailure("pipe failed");
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&actions, fds[0]);
  }
  pid_t pid = 0;
  g_child_signal = 0;
  ForwardSignals forward;
  const int err = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  if (err == 0) {
    g_child = pid;
    if (const int sig = g_child_signal) kill(pid, sig);  // one that came during the spawn
  }
  posix_spawn_file_actions_destroy(&actions);
  if (out) close(fds[1]);
  if (err != 0) {
    if (out) close(fds[0]);
    const char* hint = err != ENOENT ? "" : args[0] == "parallel" ? " (Debian package parallel: scripts/setup)"
                                        : args[0] == "sbatch"   ? " (Slurm's client: Debian package slurm-client)"
                                                                : "";
    throw RuntimeFailure("cannot start " + args[0] + ": " + std::strerror(err) + hint);
  }
  if (out) {
    char buf[4096];
    for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) out->append(buf, static_cast<std::size_t>(n));
    close(fds[0]);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw RuntimeFailure("waitpid failed");
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

namespace {

std::string self_exe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw RuntimeFailure("cannot find this executable (/proc/self/exe): " + ec.message());
  return p.string();
}

std::string axes_text(const Plan& p, const PlannedRun& r) {
  std::string s;
  for (std::size_t i = 0; i < r.labels.size(); ++i)
    s += (i ? " " : "") + p.meta["axes"][i]["name"].get<std::string>() + "=" + r.labels[i];
  return s;
}

std::vector<int> not_complete(const Plan& p) {
  std::vector<int> ids;
  for (const PlannedRun& r : p.runs)
    if (run_status(p, r).state != RunState::Complete) ids.push_back(r.id);
  return ids;
}

// one line per state; the number of runs not complete
int print_status(const Plan& p) {
  int n[4] = {0, 0, 0, 0}, pass = 0, expect_failed = 0, failed = 0;
  for (const PlannedRun& r : p.runs) {
    const RunStatus s = run_status(p, r);
    ++n[static_cast<int>(s.state)];
    if (s.state != RunState::Complete) continue;
    (s.exit_code == kExitOk ? pass : s.exit_code == kExitExpectFailed ? expect_failed : failed) += 1;
  }
  std::printf("%s: %zu runs: %d complete (%d pass, %d expect failed, %d failed), %d interrupted, %d incomplete, %d not run\n",
              p.dir.c_str(), p.runs.size(), n[3], pass, expect_failed, failed, n[2], n[1], n[0]);
  return n[0] + n[1] + n[2];
}

void add_plan(CLI::App& sweep, Commands& c) {
  struct Args {
    std::string file, out;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = sweep.add_subcommand("plan", "Read a sweep file, load every run's scenario, write DIR/runs.jsonl");
  cmd->add_option("sweep", a->file, "Sweep file (YAML, sweeps/)")->required();
  cmd->add_option("--out", a->out, "The sweep's folder")->required();
  cmd->callback([a, &c] {
    const SweepFile s = read_sweep(a->file);
    const std::vector<PlannedRun> runs = plan_sweep(s);
    write_plan(a->out, s, runs);
    std::fprintf(stderr, "duet sweep plan: %zu runs of %s -> %s\n", runs.size(), s.scenario.c_str(),
                 (fs::path(a->out) / "runs.jsonl").c_str());
    c.exit_code = kExitOk;
  });
}

void add_run_one(CLI::App& sweep, Commands& c) {
  struct Args {
    std::string dir;
    int id = 0;
    bool force = false, no_timing = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = sweep.add_subcommand("run-one", "Run one line of DIR/runs.jsonl (what every backend calls)");
  cmd->add_option("dir", a->dir, "The sweep's folder")->required();
  cmd->add_option("id", a->id, "The run's id (its line of runs.jsonl, from 0)")->required();
  cmd->add_flag("--force", a->force, "Run it even when its summary is complete");
  cmd->add_flag("--no-timing", a->no_timing, "No wall-clock columns in log.csv, whatever the sweep file says");
  cmd->callback([a, &c] {
    const Plan p = read_plan(a->dir);
    if (a->id < 0 || a->id >= static_cast<int>(p.runs.size()))
      throw InputError("id", "", std::to_string(a->id) + " is not a run of " + a->dir + " (0 to " +
                                     std::to_string(p.runs.size() - 1) + ")");
    const PlannedRun& run = p.runs[static_cast<std::size_t>(a->id)];
    const RunStatus before = run_status(p, run);
    if (before.state == RunState::Complete && !a->force) {
      std::fprintf(stderr, "run %d (%s): complete already (exit %d), not rerun\n", run.id, axes_text(p, run).c_str(),
                   before.exit_code);
      c.exit_code = kExitOk;
      return;
    }
    const Scenario s = load_scenario(run.scenario, run.overrides);
    const fs::path folder = p.dir / run.out;
    std::error_code ec;
    fs::remove_all(folder, ec);  // what an earlier, interrupted attempt left
    RunOptions opt;
    opt.out_dir = folder.string();
    opt.quiet = true;
    opt.timing = p.meta.value("timing", false) && !a->no_timing;
    const RunResult r = run_scenario(s, opt);
    const bool complete = run_status(p, run).state == RunState::Complete;
    std::fprintf(stderr, "run %d (%s): %s, exit %d, %s\n", run.id, axes_text(p, run).c_str(),
                 r.exit_code == 0 ? "pass" : r.exit_code == 1 ? "FAIL" : "stopped", r.exit_code, folder.c_str());
    c.exit_code = complete ? kExitOk : r.exit_code;
  });
}

// GNU parallel's joblog says which jobs succeeded; the summaries say which runs are complete. A
// job the joblog holds as done whose run is not complete now (its folder removed, a summary lost on
// a shared file system) would never run again under --resume-failed: the joblog is then set aside
// (parallel.joblog.old) and parallel starts afresh — run-one skips every complete run.
void reconcile_joblog(const Plan& p) {
  const fs::path joblog = p.dir / "parallel.joblog";
  std::ifstream in(joblog);
  if (!in) return;
  std::string line;
  std::getline(in, line);  // Seq Host Starttime JobRuntime Send Receive Exitval Signal Command
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::istringstream cols(line);
    for (std::string x; std::getline(cols, x, '\t');) f.push_back(x);
    if (f.size() < 9 || f[6] != "0") continue;
    const int id = std::atoi(f[0].c_str()) - 1;  // Seq counts the lines of ids.txt from 1
    if (id < 0 || id >= static_cast<int>(p.runs.size())) continue;
    if (run_status(p, p.runs[static_cast<std::size_t>(id)]).state == RunState::Complete) continue;
    in.close();
    fs::rename(joblog, p.dir / "parallel.joblog.old");
    std::fprintf(stderr, "duet sweep parallel: run %d is done in the joblog but not complete: joblog set aside\n", id);
    return;
  }
}

void add_parallel(CLI::App& sweep, Commands& c) {
  struct Args {
    std::string dir, sshloginfile, jobs = "100%";
    bool dry_run = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = sweep.add_subcommand("parallel", "Run the sweep's runs with GNU parallel (resumes: only the runs not complete)");
  cmd->add_option("dir", a->dir, "The sweep's folder")->required();
  cmd->add_option("--jobs", a->jobs, "Runs at a time on each machine (GNU parallel's --jobs)")->capture_default_str();
  cmd->add_option("--sshloginfile", a->sshloginfile,
                  "GNU parallel's --sshloginfile: spread the runs over these machines (the folder and duet at the same paths on each)");
  cmd->add_flag("--dry-run", a->dry_run, "Print the parallel command instead of running it");
  cmd->callback([a, &c] {
    // GNU parallel's forms: N, +N, -N, N% (of the cores)
    const std::string& j = a->jobs;
    const std::size_t digits = j.find_first_not_of("0123456789", j[0] == '+' || j[0] == '-' ? 1 : 0);
    if (j.empty() || (digits != std::string::npos && !(digits + 1 == j.size() && j[digits] == '%')) ||
        j.find_first_of("0123456789") == std::string::npos)
      throw InputError("--jobs " + j, "", "expected N, +N, -N or N% (GNU parallel's --jobs)");
    const Plan p = read_plan(a->dir);
    // --termseq: a run stopped by parallel (it got SIGINT / SIGTERM) has 10 s to finish its cycle
    // and write its interrupted summary before SIGKILL; parallel's default gives it 0.35 s
    std::vector<std::string> args{"parallel", "--jobs", a->jobs, "--joblog", (p.dir / "parallel.joblog").string(),
                                  "--resume-failed", "--termseq", "TERM,10000,KILL,25",
                                  "--arg-file", (p.dir / "ids.txt").string()};
    if (!a->sshloginfile.empty()) {
      if (!fs::exists(a->sshloginfile)) throw InputError("--sshloginfile " + a->sshloginfile, "", "no such file");
      args.insert(args.end(), {"--sshloginfile", fs::absolute(a->sshloginfile).string()});
    }
    args.insert(args.end(), {self_exe(), "sweep", "run-one", p.dir.string(), "{}"});
    if (a->dry_run) {
      for (std::size_t i = 0; i < args.size(); ++i) std::printf("%s'%s'", i ? " " : "", args[i].c_str());
      std::printf("\n");
      c.exit_code = kExitOk;
      return;
    }
    reconcile_joblog(p);
    std::fprintf(stderr, "duet sweep parallel: %zu runs to do of %zu\n", not_complete(p).size(), p.runs.size());
    const int code = spawn_wait(args);
    if (code != 0) std::fprintf(stderr, "duet sweep parallel: parallel exited %d\n", code);
    c.exit_code = print_status(p) == 0 ? kExitOk : kExitRuntimeFailure;
    if (const int sig = child_signal()) c.exit_code = sig == SIGINT ? kExitSigint : kExitSigterm;
  });
}

struct SlurmArgs {
  std::string dir, partition, time = "01:00:00", mem, account;
  int cpus = 1, max_running = 0;
  std::vector<std::string> extra;
  bool all = false, submit = false;
};

std::string sbatch_script(const Plan& p, const SlurmArgs& a, const std::vector<int>& ids) {
  std::string s = "#!/bin/bash\n# written by duet sweep slurm: the runs of " + p.dir.string() +
                  " not complete when it was written;\n# each array task runs the manifest line of its index.\n";
  s += "#SBATCH --job-name=duet-" + p.meta.value("name", std::string("sweep")) + "\n";
  s += "#SBATCH --array=" + id_ranges(ids) + (a.max_running > 0 ? "%" + std::to_string(a.max_running) : "") + "\n";
  s += "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=" + std::to_string(a.cpus) + "\n";
  s += "#SBATCH --time=" + a.time + "\n";
  if (!a.partition.empty()) s += "#SBATCH --partition=" + a.partition + "\n";
  if (!a.account.empty()) s += "#SBATCH --account=" + a.account + "\n";
  if (!a.mem.empty()) s += "#SBATCH --mem=" + a.mem + "\n";
  for (const std::string& e : a.extra) s += "#SBATCH " + e + "\n";
  s += "#SBATCH --output=" + (p.dir / "slurm" / "%A_%a.out").string() + "\n";
  s += "# at the time limit Slurm sends SIGTERM: the run writes its interrupted summary and is rerun on resume\n";
  s += "exec '" + self_exe() + "' sweep run-one '" + p.dir.string() + "' \"$SLURM_ARRAY_TASK_ID\"\n";
  return s;
}

void add_slurm(CLI::App& sweep, Commands& c) {
  auto a = std::make_shared<SlurmArgs>();
  CLI::App* cmd = sweep.add_subcommand("slurm", "Write an sbatch job-array script of the runs not complete; --submit submits it");
  cmd->add_option("dir", a->dir, "The sweep's folder")->required();
  cmd->add_option("--partition", a->partition, "Slurm partition (default: the cluster's)");
  cmd->add_option("--time", a->time, "Time limit of each run (Slurm's --time)")->capture_default_str();
  cmd->add_option("--cpus-per-task", a->cpus, "CPUs of each run")->check(CLI::Range(1, 1024))->capture_default_str();
  cmd->add_option("--mem", a->mem, "Memory of each run (Slurm's --mem, e.g. 2G)");
  cmd->add_option("--account", a->account, "Slurm account");
  cmd->add_option("--max-running", a->max_running, "At most this many runs at a time (the %K of --array)")
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--sbatch-option", a->extra, "Another #SBATCH line, e.g. --qos=short; repeatable")->allow_extra_args(false);
  cmd->add_flag("--all", a->all, "Every run, complete or not");
  cmd->add_flag("--submit", a->submit, "Submit the script with sbatch");
  cmd->callback([a, &c] {
    const Plan p = read_plan(a->dir);
    std::vector<int> ids;
    for (const PlannedRun& r : p.runs) ids.push_back(r.id);
    if (!a->all) ids = not_complete(p);
    c.exit_code = kExitOk;
    if (ids.empty()) {
      std::fprintf(stderr, "duet sweep slurm: all %zu runs are complete: nothing to run\n", p.runs.size());
      return;
    }
    fs::create_directories(p.dir / "slurm");
    const fs::path script = p.dir / "slurm" / "sweep.sbatch";
    std::ofstream(script) << sbatch_script(p, *a, ids);
    std::fprintf(stderr, "duet sweep slurm: %zu runs -> %s\n", ids.size(), script.c_str());
    if (!a->submit) return;
    std::string out;
    const int code = spawn_wait({"sbatch", "--parsable", script.string()}, &out);
    if (code != 0) throw RuntimeFailure("sbatch exited " + std::to_string(code));
    const std::string job = out.substr(0, out.find_first_of(";\n"));
    std::ofstream(p.dir / "slurm" / "jobs.txt", std::ios::app) << job << " " << id_ranges(ids) << "\n";
    std::printf("%s\n", job.c_str());
  });
}

void add_status(CLI::App& sweep, Commands& c) {
  struct Args {
    std::string dir;
    bool missing = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = sweep.add_subcommand("status", "How many of the sweep's runs are complete, interrupted, not run");
  cmd->add_option("dir", a->dir, "The sweep's folder")->required();
  cmd->add_flag("--missing", a->missing, "Print the ids of the runs not complete (as 0-3,7) instead");
  cmd->callback([a, &c] {
    const Plan p = read_plan(a->dir);
    if (a->missing) {
      const std::vector<int> ids = not_complete(p);
      std::printf("%s\n", id_ranges(ids).c_str());
      c.exit_code = ids.empty() ? kExitOk : kExitRuntimeFailure;
      return;
    }
    c.exit_code = print_status(p) == 0 ? kExitOk : kExitRuntimeFailure;
  });
}

void add_collect(CLI::App& sweep, Commands& c) {
  struct Args {
    std::string dir;
    bool no_maps = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = sweep.add_subcommand("collect", "DIR/sweep.csv, sweep.json and the maps from the runs' summaries");
  cmd->add_option("dir", a->dir, "The sweep's folder")->required();
  cmd->add_flag("--no-maps", a->no_maps, "Tables only (no matplotlib)");
  cmd->callback([a, &c] {
    const Plan p = read_plan(a->dir);
    const int missing = collect_sweep(p, !a->no_maps);
    if (missing) std::fprintf(stderr, "duet sweep collect: %d runs not complete (their rows say so)\n", missing);
    c.exit_code = missing == 0 ? kExitOk : kExitRuntimeFailure;
  });
}

}  // namespace

void add_sweep_commands(Commands& c) {
  CLI::App& sweep = *c.root.add_subcommand("sweep", "A matrix of runs of one scenario: plan, run (GNU parallel, Slurm), collect");
  sweep.require_subcommand(1);
  add_plan(sweep, c);
  add_run_one(sweep, c);
  add_parallel(sweep, c);
  add_slurm(sweep, c);
  add_status(sweep, c);
  add_collect(sweep, c);
}

}  // namespace duet::app
