#include "run.hpp"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "closed_loop.hpp"
#include "duet/error.hpp"
#include "exit_codes.hpp"
#include "log_columns.hpp"
#include "phases.hpp"
#include "robot_setup.hpp"
#include "run_metrics.hpp"

namespace duet::app {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int sig) { g_signal = sig; }

// SIGINT / SIGTERM stop the loop at the next cycle; the previous handlers come back afterwards.
class SignalGuard {
 public:
  SignalGuard() {
    g_signal = 0;
    old_int_ = std::signal(SIGINT, on_signal);
    old_term_ = std::signal(SIGTERM, on_signal);
  }
  ~SignalGuard() {
    std::signal(SIGINT, old_int_);
    std::signal(SIGTERM, old_term_);
  }

 private:
  void (*old_int_)(int);
  void (*old_term_)(int);
};

// the progress line on a terminal: simulated time, real-time factor, frames; twice a second at most
class Progress {
 public:
  Progress(const Scenario& s, bool quiet) : s_(s), on_(!quiet && isatty(STDERR_FILENO)) {}
  void update(std::int64_t k, double t, const FrameScheduler& frames) {
    if (!on_ || (k & 255) != 0) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ <= std::chrono::milliseconds(500)) return;
    last_ = now;
    const double wall = std::chrono::duration<double>(now - start_).count();
    if (frames.frames_total())
      std::fprintf(stderr, "\r%s  t = %7.2f / %.2f s  (%.1fx real time)  frames %lld / %lld  ", s_.name.c_str(), t,
                   s_.duration, t / wall, static_cast<long long>(frames.frames_done()),
                   static_cast<long long>(frames.frames_total()));
    else
      std::fprintf(stderr, "\r%s  t = %7.2f / %.2f s  (%.1fx real time)  ", s_.name.c_str(), t, s_.duration, t / wall);
  }
  // the run's wall time, s; ends the line
  double end() const {
    if (on_) std::fprintf(stderr, "\n");
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  // the process's CPU time since the start, s: every thread's (the loop's and the log writer's)
  double cpu() const { return process_cpu_s() - cpu_start_; }

 private:
  const Scenario& s_;
  bool on_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_ = start_;
  double cpu_start_ = process_cpu_s();

  static double process_cpu_s() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
};

std::string timestamp() {
  const std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&now));
  return buf;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw RuntimeFailure("cannot write " + path.string());
}

MetricsSetup metrics_setup(const Scenario& s, const RobotSetup& robot, const ClosedLoop& loop) {
  MetricsSetup m;
  m.scenario = s.name;
  m.mode = std::string(ik::to_string(s.ik.mode));
  m.method = std::string(ik::method_name(s.ik.mode));
  m.dt = s.ik.dt;
  if (loop.record().has_object) m.object_type = s.object.type;
  m.joint_names = robot.model.joint_names();
  m.q_low = robot.model.q_low();
  m.q_high = robot.model.q_high();
  m.tau_max = robot.model.tau_max();
  m.tolerance = loop.ik().settings().delta_d;
  m.spring_f = loop.ik().settings().spring_f;
  if (const collision::CollisionModel* cm = loop.self_collision()) {
    for (int k = 0; k < static_cast<int>(cm->pairs().size()); ++k) m.self_collision_pairs.push_back(cm->pair_name(k));
    m.self_collision_safety_distance = s.ik.self_collision.safety_distance;
  }
  return m;
}

}  // namespace

RunResult run_scenario(const Scenario& s, const RunOptions& opt) {
  // a signal during the set-up is kept: the loop then does not start, and the run still leaves its
  // (empty) log and interrupted summary
  SignalGuard signals;
  // ---- set-up: everything that can be wrong with the input fails here, before the output folder
  RobotSetup robot = RobotSetup::load(s.urdf, s.mjcf, s.home);
  ClosedLoop loop(s, robot);
  PhaseSequencer phases(s, loop);

  RunResult result;
  result.out_dir = opt.out_dir.empty() ? (fs::path("runs") / (s.name + "-" + timestamp())).string() : opt.out_dir;
  std::error_code ec;
  fs::create_directories(result.out_dir, ec);
  if (ec) throw RuntimeFailure("cannot create the results folder " + result.out_dir + ": " + ec.message());
  const fs::path out(result.out_dir);
  write_text(out / "scenario.yaml", s.resolved_yaml());
  RunLog log;
  log.open((out / "log.csv").string(), {robot.qp_joints, opt.timing, loop.object() != nullptr,
                                        loop.self_collision() != nullptr, s.log_joint_speeds,
                                        s.log_joint_positions});
  FrameScheduler frames(opt.render, out, robot.plant, robot.qp_set, s.duration, opt.quiet);
  RunMetrics metrics(metrics_setup(s, robot, loop), s.faults);
  frames.set_pair_names(metrics.setup().self_collision_pairs);

  // ---- the loop
  Progress progress(s, opt.quiet);
  std::string failure;
  ik::HandTargets targets;
  const auto total_cycles = static_cast<std::int64_t>(std::llround(s.duration / s.ik.dt));
  frames.due(loop.initial_record());
  for (std::int64_t k = 0; k < total_cycles && !g_signal && !frames.done(); ++k) {
    const double t = static_cast<double>(k) * s.ik.dt;
    phases.advance(t, loop);
    phases.desired(t, loop.ik(), targets);
    const CycleRecord& r = loop.step(k, targets, static_cast<int>(phases.index()), phases.phase().measure);
    metrics.add(r);
    if (loop.failed()) {
      failure = loop.failure();
      break;
    }
    frames.due(r);
    if (k % s.log_every == 0 && !log.write(r)) {
      failure = "cannot write the log (disk full?)";
      break;
    }
    progress.update(k, t, frames);
  }
  // the times count the log's last rows too: flush() waits for the writer to put them on disk
  const bool log_written = log.flush();
  const double wall_s = progress.end(), cpu_s = progress.cpu();
  if (!log_written && failure.empty()) failure = "cannot write the log (disk full?)";
  log.close();
  frames.close();

  // ---- summary
  metrics.finish(wall_s, cpu_s, g_signal != 0, loop.object() ? &loop.object()->figures() : nullptr);
  json& sm = result.summary;
  metrics.write(sm);
  frames.write_summary(sm);
  sm["failure"] = failure.empty() ? json(nullptr) : json(failure);
  const bool all_pass = evaluate_expectations(s, sm);
  int exit_code = failure.empty() ? kExitOk : kExitRuntimeFailure;
  if (g_signal) exit_code = g_signal == SIGINT ? kExitSigint : kExitSigterm;
  else if (exit_code == kExitOk && !all_pass) exit_code = kExitExpectFailed;
  sm["exit_code"] = exit_code;
  write_text(out / "summary.json", sm.dump(2) + "\n");
  result.exit_code = exit_code;
  return result;
}

}  // namespace duet::app
