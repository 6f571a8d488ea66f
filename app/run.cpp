#include "run.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>

#include "commands.hpp"
#include "csv_log.hpp"
#include "faults.hpp"
#include "duet/error.hpp"
#include "duet/ik/bimanual_ik.hpp"
#include "duet/ik/stabilizer.hpp"
#include "duet/pose_generator.hpp"
#include "duet/robot_model.hpp"
#include "duet/sim/plant.hpp"
#include "duet/sim/png.hpp"
#include "duet/sim/render.hpp"
#include "duet/sim/video.hpp"
#include "duet/so3.hpp"
#include "paths.hpp"
#include "robot_setup.hpp"
#include "stats.hpp"

namespace duet::app {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
constexpr double kRad2Deg = 180.0 / M_PI;

// the controller's reaction to this cycle's faults (log column `reaction`)
enum class Reaction : int {
  none = 0,
  hold_last = 1,  // a lost sensor packet: the last reading is used
  safe_hold = 2,  // a non-finite reading: the IK holds (damping) on the last finite reading
};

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

json vec_json(const Vector6d& v) {
  json a = json::array();
  for (int i = 0; i < 6; ++i) a.push_back(v[i]);
  return a;
}
// a 6-vector [m, m, m, rad, rad, rad] as reported: [m, m, m, deg, deg, deg]
Vector6d to_report_units(Vector6d v) {
  v.tail<3>() *= kRad2Deg;
  return v;
}

Isometry3d apply_ref(Isometry3d X, const PoseRef& ref) {
  X.translation() += ref.offset;
  X.linear() = so3::exp(ref.rotate) * X.linear();
  return X;
}

// The generators of one hand during one phase, anchored to the poses known at the phase's start.
struct Anchors {
  Isometry3d home, phase_start, trajectory_start;
  const Isometry3d& of(PoseRef::Kind k) const {
    return k == PoseRef::Kind::Home ? home : k == PoseRef::Kind::PhaseStart ? phase_start : trajectory_start;
  }
};

std::unique_ptr<PoseGenerator> make_generator(const GeneratorSpec& g, const GeneratorSpec& trajectory,
                                              const Anchors& a) {
  using T = GeneratorSpec::Type;
  const GeneratorSpec& s = g.type == T::Trajectory ? trajectory : g;
  const Isometry3d X = apply_ref(a.of(s.at.kind), s.at);
  switch (s.type) {
    case T::Hold: return std::make_unique<HoldGenerator>(X);
    case T::Sine: {
      SineParams p;
      p.position_amplitude = s.position_amplitude;
      p.orientation_amplitude = s.orientation_amplitude;
      p.frequency = s.frequency;
      p.phase = s.phase;
      return std::make_unique<SineGenerator>(X, p);
    }
    case T::MinJerk: return std::make_unique<MinJerkGenerator>(a.phase_start, X, s.duration);
    case T::Replay: {
      std::vector<WristSample> samples = read_wrist_csv(s.file);
      const Vector3d p0 = samples.front().p;
      const Quaterniond q0 = samples.front().q;
      for (WristSample& w : samples) {  // relative to the first sample, scaled, anchored at X
        w.p = (q0.conjugate() * (w.p - p0)).cwiseProduct(s.scale);
        w.q = q0.conjugate() * w.q;
      }
      return std::make_unique<ReplayGenerator>(std::move(samples), s.filter_time_constant, X);
    }
    case T::Trajectory: break;
  }
  return std::make_unique<HoldGenerator>(X);
}

// relative pose of B in A against R*: [R_Aᵀ(p_B − p_A); log(R*ᵀ R_Aᵀ R_B)]   (9), SPEC §2
Vector6d relative_pose(const Isometry3d& X_A, const Isometry3d& X_B, const Matrix3d& R_star) {
  Vector6d d;
  d.head<3>() = X_A.linear().transpose() * (X_B.translation() - X_A.translation());
  d.tail<3>() = so3::log(R_star.transpose() * X_A.linear().transpose() * X_B.linear());
  return d;
}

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

}  // namespace

RunResult run_scenario(const Scenario& s, const RunOptions& opt) {
  // ---- set-up: everything that can be wrong with the input fails here, before the output folder
  RobotSetup robot = RobotSetup::load(s.urdf, s.mjcf, s.home);
  robot.plant.set_timestep(s.ik.dt / s.substeps);  // one control period of the plant is Δt
  ik::BimanualIK ik(robot.model, s.ik);
  ik.reset(robot.q_home_qp);
  ik::InverseDynamicsStabilizer stabilizer(robot.model, ik::StabilizerGains::uniform(robot.model.nv(), s.stabilizer_omega));
  const int n = robot.model.nv();
  std::unique_ptr<sim::SceneObject> object = sim::make_scene_object(s.object, robot.plant);

  RunResult result;
  result.out_dir = opt.out_dir.empty() ? (fs::path("runs") / (s.name + "-" + timestamp())).string() : opt.out_dir;
  std::error_code ec;
  fs::create_directories(result.out_dir, ec);
  if (ec) throw RuntimeFailure("cannot create the results folder " + result.out_dir + ": " + ec.message());
  const fs::path out(result.out_dir);
  write_text(out / "scenario.yaml", s.resolved_yaml());

  // ---- log columns
  std::vector<std::string> cols{"t", "phase"};
  const auto add6 = [&](const std::string& p) {
    for (const char* a : {"x", "y", "z", "rx", "ry", "rz"}) cols.push_back(p + "_" + a);
  };
  add6("des_r"), add6("des_l"), add6("ref_r"), add6("ref_l"), add6("meas_r"), add6("meas_l");
  add6("err_ref"), add6("err_plant"), add6("margin_ref"), add6("margin_plant");
  for (const char* c : {"qp_status", "outcome", "qp_iterations", "qp_active"}) cols.push_back(c);
  if (opt.timing)
    for (const char* c : {"qp_solve_us", "cycle_us"}) cols.push_back(c);
  for (const char* c : {"fault", "reaction"}) cols.push_back(c);
  for (const std::string& j : robot.qp_joints) cols.push_back("tau_" + j);
  if (object)
    for (const char* c : {"obj_force", "obj_force_raw", "obj_displacement", "obj_grasped", "obj_slack", "obj_torn",
                          "obj_dropped"})
      cols.push_back(c);
  CsvLog log;
  log.open((out / "log.csv").string(), cols);

  // ---- rendering: frames on a simulated-time schedule, outside the control computation
  const RenderSettings& rs = opt.render;
  std::unique_ptr<sim::Renderer> renderer;
  std::unique_ptr<sim::VideoWriter> video;
  std::unique_ptr<sim::PngSequence> pngs;
  std::string video_error;
  sim::Overlay overlay;
  std::vector<double> stills = rs.stills;
  std::sort(stills.begin(), stills.end());
  std::size_t next_still = 0;
  std::int64_t frames_total = 0, next_frame = 0;
  if (rs.any()) {
    sim::RenderOptions ro;
    ro.width = rs.width;
    ro.height = rs.height;
    ro.camera = sim::CameraView::named(rs.camera);
    ro.font_scale = rs.width < 800 ? mjFONTSCALE_100 : mjFONTSCALE_150;  // the overlay keeps to a corner
    renderer = std::make_unique<sim::Renderer>(&robot.plant.model(), ro);
    if (rs.frames) pngs = std::make_unique<sim::PngSequence>(out / "frames");
    if (rs.video) {
      sim::VideoOptions vo;
      vo.output = out / "video.mp4";
      vo.log = out / "ffmpeg.log";
      vo.width = rs.width;
      vo.height = rs.height;
      vo.fps = rs.fps;
      vo.program = rs.ffmpeg;
      try {
        video = std::make_unique<sim::VideoWriter>(vo);
      } catch (const RuntimeFailure& e) {
        video_error = e.what();  // the run goes on; PNG frames still work
        if (!opt.quiet) std::fprintf(stderr, "duet: video: %s\n", e.what());
      }
    }
    if (rs.video || rs.frames) frames_total = static_cast<std::int64_t>(std::llround(s.duration * rs.fps));
  }
  std::int64_t frames_done = 0;

  // ---- run state
  const Vector6d tol = ik.settings().delta_d;
  Vector6d max_err_ref = Vector6d::Zero(), max_err_plant = Vector6d::Zero();
  std::int64_t outside_ref = 0, outside_plant = 0, relaxed = 0, held = 0, cycles = 0;
  double sq_track = 0.0, max_q_violation_ref = 0.0, max_q_violation_plant = 0.0;
  std::int64_t saturated_cycles = 0;  // the stabilizer's torque hit the T-N curve
  std::vector<std::int64_t> saturated_by_joint(static_cast<std::size_t>(robot.model.nv()), 0);  // ... on joint i
  int max_iterations = 0;
  LogHistogram solve_us, cycle_us, object_force;
  double object_force_min = std::numeric_limits<double>::infinity(), object_force_max = 0.0;
  std::int64_t object_slack_cycles = 0;
  Vector6d spring_commanded = ik.settings().spring_f;
  std::string failure;
  int exit_code = kExitOk;

  VectorXd q(n), qd(n), tau(n), q_true(n), qd_true(n), q_good(n), qd_good(n);

  // ---- faults (docs/faults.md): the sensor path, weaker actuators, pushes; counters
  const FaultSpec& faults = s.faults;
  SensorChannel sensors(faults, robot.qp_joints, s.seed, s.ik.dt);
  ActuatorFaults actuators(faults, robot.qp_joints, robot.model.tau_max(), robot.model.qd_max(), ik.settings().tn_knee);
  PushFaults pushes(faults, robot.plant);
  PushMonitor push_monitor(faults);
  std::int64_t dropped_packets = 0, nonfinite_readings = 0, safe_hold_cycles = 0, skipped_cycles = 0;
  std::int64_t weak_clamped_cycles = 0, push_cycles = 0;
  robot.plant.read_q(robot.qp_set, q_good);  // the last finite reading: at power-on, the start state
  robot.plant.read_qd(robot.qp_set, qd_good);
  ik::HandTargets targets;
  std::unique_ptr<PoseGenerator> gen_primary, gen_secondary;
  std::size_t phase_index = 0;
  bool entered = false;
  Isometry3d X_des_A = ik.X_ref_primary(), X_des_B = ik.X_ref_secondary();
  const Isometry3d X_home_A = ik.X_ref_primary(), X_home_B = ik.X_ref_secondary();

  const auto enter_phase = [&](std::size_t i) {
    const PhaseSpec& ph = s.phases[i];
    if (ph.bimanual) ik.set_bimanual(*ph.bimanual);
    if (ph.mode) ik.set_mode(*ph.mode);
    if (ph.spring_force) ik.set_spring(*ph.spring_force, ik.settings().spring_k);
    if (ph.capture_relative_target) ik.capture_relative_target();
    if (object && ph.grasp) object->set_grasp(robot.plant, *ph.grasp);
    // anchors: the trajectory's start pose, resolved from the current desired poses
    Anchors a_A{X_home_A, X_des_A, X_des_A};
    a_A.trajectory_start = make_generator(s.trajectory, s.trajectory, a_A)->sample(0.0).X;
    const Isometry3d T = ik.relative_target_spring();
    Anchors a_B{X_home_B, X_des_B, a_A.trajectory_start * T};
    gen_primary = make_generator(ph.primary, s.trajectory, a_A);
    gen_secondary = ph.secondary ? make_generator(*ph.secondary, s.trajectory, a_B)
                                 : std::make_unique<HoldGenerator>(X_des_B);
  };

  // one frame of the current plant state, with the desired hand poses as markers and a text overlay
  const auto draw = [&](double t_now, const Vector6d& err_ref_now) -> const sim::Frame& {
    overlay.clear();
    const Isometry3d X_WB = robot.plant.base_pose();
    const Isometry3d XA = X_WB * X_des_A, XB = X_WB * X_des_B;
    overlay.markers.emplace_back(XA.translation(), XA.linear());
    overlay.markers.emplace_back(XB.translation(), XB.linear());
    if (rs.ghost) {
      const mjModel& m = robot.plant.model();
      overlay.ghost_qpos.assign(robot.plant.data().qpos, robot.plant.data().qpos + m.nq);
      for (int i = 0; i < robot.qp_set.size(); ++i)
        overlay.ghost_qpos[static_cast<std::size_t>(robot.qp_set.qpos_adr[static_cast<std::size_t>(i)])] = ik.q_ref()[i];
    }
    char right[256];
    const Vector6d tol_now = 0.5 * (ik.d_high() - ik.d_low());
    std::snprintf(right, sizeof right, "%.2f s\n%s%s\n%.1f / %.1f mm\n%.2f / %.2f deg", t_now,
                  std::string(ik::to_string(ik.settings().mode)).c_str(), ik.settings().bimanual ? "" : " (bimanual off)",
                  err_ref_now.head<3>().cwiseAbs().maxCoeff() * 1e3, tol_now.head<3>().minCoeff() * 1e3,
                  err_ref_now.tail<3>().cwiseAbs().maxCoeff() * kRad2Deg, tol_now.tail<3>().minCoeff() * kRad2Deg);
    overlay.text_left = "time\nmode\nrelative position error\nrelative orientation error";
    overlay.text_right = right;
    return renderer->render(&robot.plant.model(), &robot.plant.mutable_data(), overlay);
  };
  const auto render_due = [&](double t_now, const Vector6d& err_now) {
    if (!renderer) return;
    while (next_frame < frames_total && t_now + 1e-9 >= static_cast<double>(next_frame) / rs.fps) {
      const sim::Frame& f = draw(t_now, err_now);
      if (video && video_error.empty()) {
        const sim::VideoStatus vs = video->write(f);
        if (!vs.ok()) video_error = vs.message;
      }
      if (pngs) {
        const sim::PngStatus ps = pngs->write(f);
        if (!ps.ok && video_error.empty()) video_error = ps.message;
      }
      ++next_frame;
      ++frames_done;
    }
    while (next_still < stills.size() && t_now + 1e-9 >= stills[next_still]) {
      char name[64];
      std::snprintf(name, sizeof name, "still_%.3f.png", stills[next_still]);
      const sim::PngStatus ps = sim::write_png(out / name, draw(t_now, err_now));
      if (!ps.ok && video_error.empty()) video_error = ps.message;
      ++next_still;
    }
  };

  SignalGuard signals;
  const bool progress = !opt.quiet && isatty(STDERR_FILENO);
  const auto wall_start = std::chrono::steady_clock::now();
  auto last_progress = wall_start;
  const auto total_cycles = static_cast<std::int64_t>(std::llround(s.duration / s.ik.dt));

  render_due(0.0, Vector6d::Zero());
  for (std::int64_t k = 0; k < total_cycles; ++k) {
    if (g_signal) break;
    if (!stills.empty() && next_still == stills.size() && !rs.video && !rs.frames) break;  // all stills taken
    const double t = static_cast<double>(k) * s.ik.dt;
    while (!entered || (phase_index + 1 < s.phases.size() && t >= s.phases[phase_index + 1].start - 1e-12)) {
      if (entered) ++phase_index;
      entered = true;
      enter_phase(phase_index);
    }
    const double t_phase = t - s.phases[phase_index].start;

    // desired poses, Fig. 3(a)
    const PoseSample sa = gen_primary->sample(t_phase);
    targets.X_des_primary = sa.X;
    targets.V_des_primary = sa.V;
    if (ik.settings().bimanual) {
      targets.X_des_secondary = ik.X_des_secondary_used();
    } else {
      const PoseSample sb = gen_secondary->sample(t_phase);
      targets.X_des_secondary = sb.X;
      targets.V_des_secondary = sb.V;
    }
    X_des_A = sa.X;

    // a skipped cycle: no controller at all, the plant keeps the last torque (zero-order hold)
    bool skipped = false;
    for (const SkippedCycles& w : faults.skips) skipped = skipped || in_window(w.start, w.cycles, k, s.ik.dt);
    unsigned fault = skipped ? kFaultSkipped : 0u;
    Reaction reaction = Reaction::none;
    if (!skipped) {
      // the joint sensors, through their faults; a non-finite reading is never used
      robot.plant.read_q(robot.qp_set, q_true);
      robot.plant.read_qd(robot.qp_set, qd_true);
      fault |= sensors.read(k, q_true, qd_true, q, qd);
      const bool blind = (fault & kFaultNonFinite) != 0;
      if (blind) {
        q = q_good, qd = qd_good;
        reaction = Reaction::safe_hold;
      } else {
        q_good = q, qd_good = qd;
        if (fault & kFaultDropped) reaction = Reaction::hold_last;
      }
      dropped_packets += (fault & kFaultDropped) != 0;
      nonfinite_readings += blind;
      safe_hold_cycles += blind;

      // IK, Fig. 3(b): while blind the reference holds (damping) instead of moving on
      blind ? ik.hold() : ik.step(targets);
      X_des_B = ik.settings().bimanual ? ik.X_des_secondary_used() : targets.X_des_secondary;

      // stabilizer, Fig. 3(c), on the reading; a weaker actuator delivers less; other joints hold
      stabilizer.compute(ik.q_ref(), ik.qd_ref(), ik.qdd_ref(), q, qd, tau);
      if (stabilizer.saturated()) {
        ++saturated_cycles;
        for (std::size_t i = 0; i < saturated_by_joint.size(); ++i)
          saturated_by_joint[i] += stabilizer.saturated(static_cast<Eigen::Index>(i));
      }
      if (actuators.apply(qd_true, tau)) fault |= kFaultWeakClamp;
      weak_clamped_cycles += (fault & kFaultWeakClamp) != 0;
      if (!tau.allFinite()) {  // the stabilizer maps NaN to 0: this is a bug, not a fault
        failure = "non-finite torque from the stabilizer at t = " + std::to_string(t) + " s";
        exit_code = kExitRuntimeFailure;
        break;
      }
      robot.hold_other_joints();
      robot.plant.set_torques(robot.qp_set, tau);
    }
    skipped_cycles += skipped;
    const ik::CycleReport& rep = ik.report();
    if (pushes.apply(robot.plant, t)) fault |= kFaultPush;
    push_cycles += (fault & kFaultPush) != 0;
    const sim::StepStatus st = robot.plant.step(s.substeps);
    if (!st.ok()) {
      failure = sim::describe(st);
      exit_code = kExitRuntimeFailure;
      break;
    }

    if (object) {
      object->update(robot.plant, t + s.ik.dt);
      if (s.phases[phase_index].measure) {
        const double f = object->figures().force;
        object_force.add(f);
        object_force_min = std::min(object_force_min, f);
        object_force_max = std::max(object_force_max, f);
        object_slack_cycles += object->figures().slack;
        spring_commanded = ik.settings().spring_f;
      }
    }

    // measurements after the step (time t + dt), in the base frame (the controller's W)
    const Isometry3d X_A = robot.plant.hand_pose_base(sim::Hand::right);
    const Isometry3d X_B = robot.plant.hand_pose_base(sim::Hand::left);
    const Matrix3d& R_star = ik.relative_target().linear();
    const Vector6d d_low = ik.d_low(), d_high = ik.d_high();
    const Vector6d center = 0.5 * (d_low + d_high);
    const Vector6d d_ref = ik.d();
    const Vector6d d_plant = relative_pose(X_A, X_B, R_star);
    const Vector6d err_ref = d_ref - center, err_plant = d_plant - center;
    const Vector6d margin_ref = (d_ref - d_low).cwiseMin(d_high - d_ref);
    const Vector6d margin_plant = (d_plant - d_low).cwiseMin(d_high - d_plant);
    const bool bimanual_on = ik.settings().bimanual;
    if (bimanual_on) {
      max_err_ref = max_err_ref.cwiseMax(err_ref.cwiseAbs());
      max_err_plant = max_err_plant.cwiseMax(err_plant.cwiseAbs());
      outside_ref += margin_ref.minCoeff() < 0.0;
      outside_plant += margin_plant.minCoeff() < 0.0;
    }
    if (reaction != Reaction::safe_hold && !skipped) {  // cycles the IK really solved
      relaxed += rep.outcome == ik::CycleOutcome::Relaxed;
      held += rep.outcome == ik::CycleOutcome::Held;
      max_iterations = std::max(max_iterations, rep.iterations);
      solve_us.add(rep.solve_time_us);
      cycle_us.add(rep.cycle_time_us);
    }
    sq_track += (X_A.translation() - sa.X.translation()).squaredNorm();
    robot.plant.read_q(robot.qp_set, q_true);
    const VectorXd& ql = robot.model.q_low();
    const VectorXd& qh = robot.model.q_high();
    max_q_violation_ref = std::max({max_q_violation_ref, (ql - ik.q_ref()).maxCoeff(), (ik.q_ref() - qh).maxCoeff()});
    max_q_violation_plant = std::max({max_q_violation_plant, (ql - q_true).maxCoeff(), (q_true - qh).maxCoeff()});
    push_monitor.sample(t + s.ik.dt, (X_A.translation() - ik.X_ref_primary().translation()).norm(),
                        (X_B.translation() - ik.X_ref_secondary().translation()).norm());
    ++cycles;

    render_due(t + s.ik.dt, err_ref);

    if (k % s.log_every == 0) {
      log.value(t + s.ik.dt);
      log.value(static_cast<int>(phase_index));
      const auto pose6 = [&](const Isometry3d& X) {
        log.values(X.translation());
        log.values(so3::log(X.linear()));
      };
      pose6(sa.X), pose6(X_des_B), pose6(ik.X_ref_primary()), pose6(ik.X_ref_secondary()), pose6(X_A), pose6(X_B);
      log.values(err_ref), log.values(err_plant), log.values(margin_ref), log.values(margin_plant);
      if (skipped) {
        // no controller ran: the IK's report is the previous cycle's, so none of it is logged
        for (const int none : {-1, -1, 0, -1}) log.value(none);
        if (opt.timing) {
          log.value(0.0);
          log.value(0.0);
        }
      } else {
        log.value(static_cast<int>(rep.status));
        log.value(static_cast<int>(rep.outcome));
        log.value(rep.iterations);
        log.value(rep.active_rows + rep.active_bounds);
        if (opt.timing) {
          log.value(rep.solve_time_us);
          log.value(rep.cycle_time_us);
        }
      }
      log.value(static_cast<int>(fault));
      log.value(static_cast<int>(reaction));
      log.values(tau);
      if (object) {
        const sim::ObjectFigures& of = object->figures();
        log.value(of.force);
        log.value(of.force_raw);
        log.value(of.displacement);
        log.value(static_cast<int>(of.grasped));
        log.value(static_cast<int>(of.slack));
        log.value(static_cast<int>(of.torn));
        log.value(static_cast<int>(of.dropped));
      }
      if (!log.end_row()) {
        failure = "cannot write the log (disk full?)";
        exit_code = kExitRuntimeFailure;
        break;
      }
    }
    if (progress && (k & 255) == 0) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_progress > std::chrono::milliseconds(500)) {
        last_progress = now;
        const double wall = std::chrono::duration<double>(now - wall_start).count();
        if (frames_total)
          std::fprintf(stderr, "\r%s  t = %7.2f / %.2f s  (%.1fx real time)  frames %lld / %lld  ", s.name.c_str(), t,
                       s.duration, t / wall, static_cast<long long>(frames_done), static_cast<long long>(frames_total));
        else
          std::fprintf(stderr, "\r%s  t = %7.2f / %.2f s  (%.1fx real time)  ", s.name.c_str(), t, s.duration, t / wall);
      }
    }
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (progress) std::fprintf(stderr, "\n");
  const bool log_ok = log.flush();
  log.close();
  if (!log_ok && exit_code == kExitOk) {
    failure = "cannot write the log (disk full?)";
    exit_code = kExitRuntimeFailure;
  }

  if (video) {
    const sim::VideoStatus vs = video->close();
    if (!vs.ok() && video_error.empty()) video_error = vs.message;
  }

  // ---- summary
  const double simulated = static_cast<double>(cycles) * s.ik.dt;
  json& sm = result.summary;
  sm["scenario"] = s.name;
  sm["mode"] = std::string(ik::to_string(s.ik.mode));  // the scenario's ik.mode (phases may switch it for a while, e.g. to release)
  sm["duration_s"] = simulated;
  sm["cycles"] = cycles;
  sm["wall_s"] = wall_s;
  sm["realtime_factor"] = wall_s > 0 ? simulated / wall_s : 0.0;
  sm["tolerance"] = vec_json(to_report_units(tol));
  sm["relative_error"]["reference"]["max_abs"] = vec_json(to_report_units(max_err_ref));
  sm["relative_error"]["plant"]["max_abs"] = vec_json(to_report_units(max_err_plant));
  sm["samples_outside_band"]["reference"] = outside_ref;
  sm["samples_outside_band"]["plant"] = outside_plant;
  sm["qp"]["solve_us"] = {{"median", solve_us.quantile(0.5)}, {"p99", solve_us.quantile(0.99)}, {"max", solve_us.max()}};
  sm["qp"]["cycle_us"] = {{"median", cycle_us.quantile(0.5)}, {"p99", cycle_us.quantile(0.99)}, {"max", cycle_us.max()}};
  sm["qp"]["infeasible_cycles"] = relaxed + held;
  sm["qp"]["relaxed_cycles"] = relaxed;
  sm["qp"]["held_cycles"] = held;
  sm["qp"]["max_iterations"] = max_iterations;
  sm["tracking"]["primary_rms_position"] = cycles ? std::sqrt(sq_track / static_cast<double>(cycles)) : 0.0;
  sm["joint_limits"]["max_violation_reference"] = std::max(0.0, max_q_violation_ref);
  sm["joint_limits"]["max_violation_plant"] = std::max(0.0, max_q_violation_plant);
  sm["stabilizer"]["saturated_cycles"] = saturated_cycles;
  // which joints, for the cycles above (a joint that never saturated is left out)
  json by_joint = json::object();
  for (std::size_t i = 0; i < saturated_by_joint.size(); ++i)
    if (saturated_by_joint[i] > 0) by_joint[robot.model.joint_names()[i]] = saturated_by_joint[i];
  sm["stabilizer"]["saturated_cycles_by_joint"] = by_joint;
  if (faults.any()) {
    json& fj = sm["faults"];
    fj["latency_cycles"] = faults.latency;
    fj["dropped_packets"] = dropped_packets;
    fj["nonfinite_readings"] = nonfinite_readings;
    fj["safe_hold_cycles"] = safe_hold_cycles;
    fj["skipped_cycles"] = skipped_cycles;
    fj["weak_actuator_clamped_cycles"] = weak_clamped_cycles;
    fj["push_cycles"] = push_cycles;
    json pj = json::array();
    int recovered = 0;
    double max_excursion = 0.0, max_recovery = 0.0;
    for (std::size_t i = 0; i < faults.pushes.size(); ++i) {
      const Push& u = faults.pushes[i];
      const PushMonitor::Figures& f = push_monitor.figures()[i];
      pj.push_back({{"hand", u.hand == sim::Hand::right ? "right" : "left"},
                    {"force", u.force.norm()},
                    {"start", u.start},
                    {"duration", u.duration},
                    {"baseline_error", f.baseline},
                    {"excursion", f.excursion},
                    {"excursion_time", f.excursion_time},
                    {"recovered", f.recovery_time.has_value()},
                    {"recovery_time", f.recovery_time ? json(*f.recovery_time) : json(nullptr)}});
      recovered += f.recovery_time.has_value();
      max_excursion = std::max(max_excursion, f.excursion);
      if (f.recovery_time) max_recovery = std::max(max_recovery, *f.recovery_time);
    }
    fj["pushes"] = pj;
    // over all pushes, for expect: lines (m, s)
    fj["pushes_recovered"] = recovered;
    fj["push_max_excursion"] = max_excursion;
    fj["push_max_recovery_time"] = max_recovery;
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  sm["resources"]["peak_rss_mb"] = static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: kB
  if (object) {
    const sim::ObjectFigures& of = object->figures();
    json& oj = sm["object"];
    oj["type"] = s.object.type;
    oj["torn"] = of.torn;
    oj["tear_time"] = of.torn ? json(of.tear_time) : json(nullptr);
    oj["tear_tension"] = of.torn ? json(of.tear_tension) : json(nullptr);
    oj["dropped"] = of.dropped;
    oj["drop_time"] = of.dropped ? json(of.drop_time) : json(nullptr);
    oj["slack_cycles"] = object_slack_cycles;
    oj["max_displacement"] = of.max_displacement;
    oj["force"]["commanded"] = spring_commanded.head<3>().norm();
    if (object_force.count()) {
      oj["force"]["measured"] = {{"median", object_force.quantile(0.5)}, {"min", object_force_min}, {"max", object_force_max}};
      const double fc = spring_commanded.head<3>().norm();
      const double e_min = fc > 0 ? object_force_min / fc - 1.0 : 0.0;
      const double e_max = fc > 0 ? object_force_max / fc - 1.0 : 0.0;
      oj["force"]["relative_error"] = {{"median", fc > 0 ? object_force.quantile(0.5) / fc - 1.0 : 0.0},
                                       {"min", e_min}, {"max", e_max},
                                       {"max_abs", std::max(std::abs(e_min), std::abs(e_max))}};
    }
  }
  if (renderer) {
    json& rj = sm["render"];
    rj["camera"] = rs.camera;
    rj["width"] = rs.width;
    rj["height"] = rs.height;
    rj["fps"] = rs.fps;
    rj["frames"] = frames_done;
    rj["video"] = video ? json((out / "video.mp4").string()) : json(nullptr);
    rj["error"] = video_error.empty() ? json(nullptr) : json(video_error);
  }
  sm["interrupted"] = g_signal != 0;
  sm["failure"] = failure.empty() ? json(nullptr) : json(failure);

  bool all_pass = evaluate_expectations(s, sm);
  if (g_signal) exit_code = g_signal == SIGINT ? kExitSigint : kExitSigterm;
  else if (exit_code == kExitOk && !all_pass) exit_code = kExitExpectFailed;
  sm["exit_code"] = exit_code;
  write_text(out / "summary.json", sm.dump(2) + "\n");
  result.exit_code = exit_code;
  return result;
}

const std::vector<std::string>& summary_metrics() {
  // kept next to the writer above; test SummaryMetrics.EveryNameIsInARunsSummary runs a scenario
  // with an object and faults and finds each of them
  static const std::vector<std::string> names{
      "duration_s", "cycles", "wall_s", "realtime_factor", "tolerance",
      "relative_error.reference.max_abs", "relative_error.plant.max_abs",
      "samples_outside_band.reference", "samples_outside_band.plant",
      "qp.solve_us.median", "qp.solve_us.p99", "qp.solve_us.max", "qp.cycle_us.median", "qp.cycle_us.p99",
      "qp.cycle_us.max", "qp.infeasible_cycles", "qp.relaxed_cycles", "qp.held_cycles", "qp.max_iterations",
      "tracking.primary_rms_position", "joint_limits.max_violation_reference", "joint_limits.max_violation_plant",
      "stabilizer.saturated_cycles", "resources.peak_rss_mb", "interrupted",
      "faults.latency_cycles", "faults.dropped_packets", "faults.nonfinite_readings", "faults.safe_hold_cycles",
      "faults.skipped_cycles", "faults.weak_actuator_clamped_cycles", "faults.push_cycles",
      "faults.pushes_recovered", "faults.push_max_excursion", "faults.push_max_recovery_time",
      "object.torn", "object.tear_time", "object.tear_tension", "object.dropped", "object.drop_time",
      "object.slack_cycles", "object.max_displacement", "object.force.commanded", "object.force.measured.median",
      "object.force.measured.min", "object.force.measured.max", "object.force.relative_error.median",
      "object.force.relative_error.min", "object.force.relative_error.max", "object.force.relative_error.max_abs"};
  return names;
}

const json* find_figure(const json& summary, const std::string& path) {
  const json* node = &summary;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!node->is_object() || !node->contains(key)) return nullptr;
    node = &(*node)[key];
    if (dot == std::string::npos) return node;
    start = dot + 1;
  }
}

bool evaluate_expectations(const Scenario& s, json& summary) {
  const auto lookup = [&](const std::string& path) { return find_figure(summary, path); };
  const auto as_values = [](const json& j, std::vector<double>& out) {
    out.clear();
    if (j.is_number() || j.is_boolean()) out.push_back(j.is_boolean() ? (j.get<bool>() ? 1.0 : 0.0) : j.get<double>());
    else if (j.is_array())
      for (const json& x : j)
        if (x.is_number()) out.push_back(x.get<double>());
        else return false;
    else return false;
    return true;
  };
  json verdict = json::array();
  bool all = true;
  std::vector<double> lhs, rhs;
  for (const Expectation& e : s.expect) {
    json line{{"expect", e.text}, {"where", e.where}};
    bool pass = false;
    std::string note;
    const json* m = lookup(e.metric);
    if (!m || !as_values(*m, lhs)) {
      note = "no figure '" + e.metric + "' in the summary";
    } else {
      line["value"] = *m;
      rhs = e.rhs_values;
      if (!e.rhs_name.empty()) {
        const json* r = lookup(e.rhs_name);
        std::vector<double> base;
        if (!r || !as_values(*r, base)) {
          note = "no figure '" + e.rhs_name + "' in the summary";
          rhs.clear();
        } else {
          if (rhs.empty()) rhs.assign(base.size(), 0.0);
          if (rhs.size() == 1) rhs.assign(base.size(), rhs[0]);
          if (base.size() == 1) base.assign(rhs.size(), base[0]);
          if (rhs.size() != base.size()) {
            note = "sizes differ";
            rhs.clear();
          } else {
            for (std::size_t i = 0; i < rhs.size(); ++i) rhs[i] += base[i];
          }
        }
      }
      if (!rhs.empty()) {
        line["bound"] = rhs;
        if (rhs.size() == 1) rhs.assign(lhs.size(), rhs[0]);
        if (rhs.size() != lhs.size()) {
          note = "the figure has " + std::to_string(lhs.size()) + " values, the bound " + std::to_string(rhs.size());
        } else {
          pass = true;
          for (std::size_t i = 0; i < lhs.size(); ++i) {
            const double a = lhs[i], b = rhs[i];
            const bool ok = e.op == "<" ? a < b : e.op == "<=" ? a <= b : e.op == ">" ? a > b
                          : e.op == ">=" ? a >= b : e.op == "==" ? a == b : a != b;
            pass = pass && ok;
          }
        }
      }
    }
    line["pass"] = pass;
    if (!note.empty()) line["note"] = note;
    all = all && pass;
    verdict.push_back(line);
  }
  summary["verdict"] = verdict;
  summary["pass"] = all;
  return all;
}

}  // namespace duet::app
