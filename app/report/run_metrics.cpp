#include "run_metrics.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>

namespace duet::app {
namespace {

using json = nlohmann::json;
using T = RunMetrics::Totals;
constexpr double kRad2Deg = 180.0 / M_PI;

json six(const Vector6d& v) {
  json a = json::array();
  for (int i = 0; i < 6; ++i) a.push_back(v[i]);
  return a;
}

// a 6-vector [m, m, m, rad, rad, rad] as reported: [m, m, m, deg, deg, deg]
json report_units(Vector6d v) {
  v.tail<3>() *= kRad2Deg;
  return six(v);
}

double simulated(const RunMetrics& m) { return static_cast<double>(m.totals().cycles) * m.setup().dt; }
double commanded_force(const RunMetrics& m) { return m.totals().spring_commanded.head<3>().norm(); }
// measured / commanded − 1 (0 without a commanded force)
double relative_force(const RunMetrics& m, double f) {
  const double fc = commanded_force(m);
  return fc > 0 ? f / fc - 1.0 : 0.0;
}
json nullable(bool has, double x) { return has ? json(x) : json(nullptr); }

json saturated_by_joint(const RunMetrics& m) {
  // which joints, for stabilizer.saturated_cycles (a joint that never saturated is left out)
  json by_joint = json::object();
  const std::vector<std::int64_t>& n = m.totals().saturated_by_joint;
  for (std::size_t i = 0; i < n.size(); ++i)
    if (n[i] > 0) by_joint[m.setup().joint_names[i]] = n[i];
  return by_joint;
}

// the stabilizer's chatter: the RMS of the torque's second difference over the run, as a fraction of
// the joint's rated torque, for the joint where it is largest (−1: no joint, or too short a run)
Eigen::Index chatter_joint(const RunMetrics& m) {
  const RunMetrics::Totals& t = m.totals();
  if (t.chatter_samples == 0 || t.chatter_sq.size() == 0) return -1;
  Eigen::Index worst = 0;
  (t.chatter_sq.array() / m.setup().tau_max.array().square()).maxCoeff(&worst);
  return worst;
}
double chatter(const RunMetrics& m) {
  const Eigen::Index j = chatter_joint(m);
  if (j < 0) return 0.0;
  const RunMetrics::Totals& t = m.totals();
  return std::sqrt(t.chatter_sq[j] / static_cast<double>(t.chatter_samples)) / m.setup().tau_max[j];
}
json chatter_joint_name(const RunMetrics& m) {
  const Eigen::Index j = chatter_joint(m);
  return j < 0 ? json(nullptr) : json(m.setup().joint_names[static_cast<std::size_t>(j)]);
}

json push_list(const RunMetrics& m) {
  json pj = json::array();
  for (std::size_t i = 0; i < m.faults().pushes.size(); ++i) {
    const Push& u = m.faults().pushes[i];
    const PushMonitor::Figures& f = m.pushes().figures()[i];
    pj.push_back({{"hand", u.hand == sim::Hand::right ? "right" : "left"},
                  {"force", u.force.norm()},
                  {"start", u.start},
                  {"duration", u.duration},
                  {"baseline_error", f.baseline},
                  {"excursion", f.excursion},
                  {"excursion_time", f.excursion_time},
                  {"recovered", f.recovery_time.has_value()},
                  {"recovery_time", f.recovery_time ? json(*f.recovery_time) : json(nullptr)}});
  }
  return pj;
}

// over all pushes, for expect: lines (count, m, s)
int pushes_recovered(const RunMetrics& m) {
  int n = 0;
  for (const PushMonitor::Figures& f : m.pushes().figures()) n += f.recovery_time.has_value();
  return n;
}
double push_max_excursion(const RunMetrics& m) {
  double x = 0.0;
  for (const PushMonitor::Figures& f : m.pushes().figures()) x = std::max(x, f.excursion);
  return x;
}
double push_max_recovery(const RunMetrics& m) {
  double x = 0.0;
  for (const PushMonitor::Figures& f : m.pushes().figures())
    if (f.recovery_time) x = std::max(x, *f.recovery_time);
  return x;
}

// the name of a pair index, "" for none
json pair_name(const RunMetrics& m, int k) {
  return k >= 0 ? json(m.setup().self_collision_pairs[static_cast<std::size_t>(k)]) : json(nullptr);
}

double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: kB
}

enum class When { always, faults, object, object_measured, self_collision };

struct Figure {
  const char* name;  // dotted path in summary.json
  When when;
  bool expect;  // an expect: line may name it (a number, a boolean or a list of numbers)
  json (*value)(const RunMetrics& m);
};

// every figure of summary.json that the run metrics write
const Figure kFigures[] = {
    {"scenario", When::always, false, [](const RunMetrics& m) { return json(m.setup().scenario); }},
    // the scenario's ik.mode (phases may switch it for a while, e.g. to release)
    {"mode", When::always, false, [](const RunMetrics& m) { return json(m.setup().mode); }},
    {"method", When::always, false, [](const RunMetrics& m) { return json(m.setup().method); }},
    {"duration_s", When::always, true, [](const RunMetrics& m) { return json(simulated(m)); }},
    {"cycles", When::always, true, [](const RunMetrics& m) { return json(m.totals().cycles); }},
    {"wall_s", When::always, true, [](const RunMetrics& m) { return json(m.totals().wall_s); }},
    {"realtime_factor", When::always, true,
     [](const RunMetrics& m) { return json(m.totals().wall_s > 0 ? simulated(m) / m.totals().wall_s : 0.0); }},
    // the loop's CPU time, every thread's: the log's writer runs beside the control thread
    {"cpu_s", When::always, true, [](const RunMetrics& m) { return json(m.totals().cpu_s); }},
    {"tolerance", When::always, true, [](const RunMetrics& m) { return report_units(m.setup().tolerance); }},
    {"relative_error.reference.max_abs", When::always, true,
     [](const RunMetrics& m) { return report_units(m.totals().max_err_ref); }},
    {"relative_error.plant.max_abs", When::always, true,
     [](const RunMetrics& m) { return report_units(m.totals().max_err_plant); }},
    // how far outside the band, per axis (0: never): what a relaxed cycle cost at the reference, and
    // the plant's excess over the band (its claims: band + the stabilizer's tracking error)
    {"relative_error.reference.max_outside", When::always, true,
     [](const RunMetrics& m) { return report_units(m.totals().max_outside_ref); }},
    {"relative_error.plant.max_outside", When::always, true,
     [](const RunMetrics& m) { return report_units(m.totals().max_outside_plant); }},
    {"samples_outside_band.reference", When::always, true, [](const RunMetrics& m) { return json(m.totals().outside_ref); }},
    {"samples_outside_band.plant", When::always, true, [](const RunMetrics& m) { return json(m.totals().outside_plant); }},
    {"qp.solve_us.median", When::always, true, [](const RunMetrics& m) { return json(m.totals().solve_us.quantile(0.5)); }},
    {"qp.solve_us.p99", When::always, true, [](const RunMetrics& m) { return json(m.totals().solve_us.quantile(0.99)); }},
    {"qp.solve_us.max", When::always, true, [](const RunMetrics& m) { return json(m.totals().solve_us.max()); }},
    {"qp.cycle_us.median", When::always, true, [](const RunMetrics& m) { return json(m.totals().cycle_us.quantile(0.5)); }},
    {"qp.cycle_us.p99", When::always, true, [](const RunMetrics& m) { return json(m.totals().cycle_us.quantile(0.99)); }},
    {"qp.cycle_us.max", When::always, true, [](const RunMetrics& m) { return json(m.totals().cycle_us.max()); }},
    {"qp.infeasible_cycles", When::always, true,
     [](const RunMetrics& m) { return json(m.totals().relaxed + m.totals().held); }},
    {"qp.relaxed_cycles", When::always, true, [](const RunMetrics& m) { return json(m.totals().relaxed); }},
    // which band rows the relaxed cycles moved, and by how much at most (m/s², rad/s² of d̈)
    {"qp.relaxed_cycles_by_axis", When::always, true, [](const RunMetrics& m) { return json(m.totals().relaxed_by_axis); }},
    {"qp.band_slack.max_abs", When::always, true, [](const RunMetrics& m) { return six(m.totals().max_band_slack); }},
    // the relaxed cycles that moved a T-N row (34)-(35), the largest move (N·m of M q̈) and its joint
    {"qp.torque_slack.cycles", When::always, true, [](const RunMetrics& m) { return json(m.totals().torque_relaxed); }},
    {"qp.torque_slack.max_abs", When::always, true, [](const RunMetrics& m) { return json(m.totals().max_torque_slack); }},
    {"qp.torque_slack.joint", When::always, false,
     [](const RunMetrics& m) {
       const int j = m.totals().max_torque_slack_joint;
       return j < 0 ? json(nullptr) : json(m.setup().joint_names[static_cast<std::size_t>(j)]);
     }},
    {"qp.held_cycles", When::always, true, [](const RunMetrics& m) { return json(m.totals().held); }},
    {"qp.max_iterations", When::always, true, [](const RunMetrics& m) { return json(m.totals().max_iterations); }},
    {"tracking.primary_rms_position", When::always, true,
     [](const RunMetrics& m) {
       const T& t = m.totals();
       return json(t.cycles ? std::sqrt(t.sq_track / static_cast<double>(t.cycles)) : 0.0);
     }},
    {"joint_limits.max_violation_reference", When::always, true,
     [](const RunMetrics& m) { return json(std::max(0.0, m.totals().max_q_violation_ref)); }},
    {"joint_limits.max_violation_plant", When::always, true,
     [](const RunMetrics& m) { return json(std::max(0.0, m.totals().max_q_violation_plant)); }},
    {"base.max_tilt", When::always, true, [](const RunMetrics& m) { return json(m.totals().max_base_tilt); }},
    {"base.max_tilt_time", When::always, true, [](const RunMetrics& m) { return json(m.totals().max_base_tilt_t); }},
    {"stabilizer.saturated_cycles", When::always, true, [](const RunMetrics& m) { return json(m.totals().saturated_cycles); }},
    {"stabilizer.saturated_cycles_by_joint", When::always, false, saturated_by_joint},
    {"stabilizer.chatter", When::always, true, [](const RunMetrics& m) { return json(chatter(m)); }},
    {"stabilizer.chatter_joint", When::always, false, chatter_joint_name},
    {"resources.peak_rss_mb", When::always, true, [](const RunMetrics&) { return json(peak_rss_mb()); }},
    {"interrupted", When::always, true, [](const RunMetrics& m) { return json(m.totals().interrupted); }},
    {"faults.latency_cycles", When::faults, true, [](const RunMetrics& m) { return json(m.faults().latency); }},
    {"faults.dropped_packets", When::faults, true, [](const RunMetrics& m) { return json(m.totals().dropped_packets); }},
    {"faults.nonfinite_readings", When::faults, true,
     [](const RunMetrics& m) { return json(m.totals().nonfinite_readings); }},
    {"faults.safe_hold_cycles", When::faults, true, [](const RunMetrics& m) { return json(m.totals().safe_hold_cycles); }},
    {"faults.skipped_cycles", When::faults, true, [](const RunMetrics& m) { return json(m.totals().skipped_cycles); }},
    {"faults.weak_actuator_clamped_cycles", When::faults, true,
     [](const RunMetrics& m) { return json(m.totals().weak_clamped_cycles); }},
    {"faults.push_cycles", When::faults, true, [](const RunMetrics& m) { return json(m.totals().push_cycles); }},
    {"faults.pushes", When::faults, false, push_list},
    {"faults.pushes_recovered", When::faults, true, [](const RunMetrics& m) { return json(pushes_recovered(m)); }},
    {"faults.push_max_excursion", When::faults, true, [](const RunMetrics& m) { return json(push_max_excursion(m)); }},
    {"faults.push_max_recovery_time", When::faults, true, [](const RunMetrics& m) { return json(push_max_recovery(m)); }},
    {"self_collision.safety_distance", When::self_collision, true,
     [](const RunMetrics& m) { return json(m.setup().self_collision_safety_distance); }},
    {"self_collision.min_distance.reference", When::self_collision, true,
     [](const RunMetrics& m) { return json(m.totals().sc_min_ref); }},
    {"self_collision.min_distance.plant", When::self_collision, true,
     [](const RunMetrics& m) { return json(m.totals().sc_min_plant); }},
    {"self_collision.closest_pair.reference", When::self_collision, false,
     [](const RunMetrics& m) { return pair_name(m, m.totals().sc_pair_ref); }},
    {"self_collision.closest_pair.plant", When::self_collision, false,
     [](const RunMetrics& m) { return pair_name(m, m.totals().sc_pair_plant); }},
    {"self_collision.closest_time.reference", When::self_collision, true,
     [](const RunMetrics& m) { return json(m.totals().sc_time_ref); }},
    {"self_collision.closest_time.plant", When::self_collision, true,
     [](const RunMetrics& m) { return json(m.totals().sc_time_plant); }},
    {"self_collision.reference_samples_below_safety", When::self_collision, true,
     [](const RunMetrics& m) { return json(m.totals().sc_ref_below_safety); }},
    {"self_collision.contact_cycles", When::self_collision, true,
     [](const RunMetrics& m) { return json(m.totals().sc_contact_cycles); }},
    {"self_collision.max_rows", When::self_collision, true, [](const RunMetrics& m) { return json(m.totals().sc_max_rows); }},
    {"object.type", When::object, false, [](const RunMetrics& m) { return json(*m.setup().object_type); }},
    {"object.torn", When::object, true, [](const RunMetrics& m) { return json(m.totals().object.torn); }},
    {"object.tear_time", When::object, true,
     [](const RunMetrics& m) { return nullable(m.totals().object.torn, m.totals().object.tear_time); }},
    {"object.tear_tension", When::object, true,
     [](const RunMetrics& m) { return nullable(m.totals().object.torn, m.totals().object.tear_tension); }},
    {"object.dropped", When::object, true, [](const RunMetrics& m) { return json(m.totals().object.dropped); }},
    {"object.drop_time", When::object, true,
     [](const RunMetrics& m) { return nullable(m.totals().object.dropped, m.totals().object.drop_time); }},
    {"object.slack_cycles", When::object, true, [](const RunMetrics& m) { return json(m.totals().object_slack_cycles); }},
    {"object.max_displacement", When::object, true,
     [](const RunMetrics& m) { return json(m.totals().object.max_displacement); }},
    {"object.force.commanded", When::object, true, [](const RunMetrics& m) { return json(commanded_force(m)); }},
    {"object.force.measured.median", When::object_measured, true,
     [](const RunMetrics& m) { return json(m.totals().object_force.quantile(0.5)); }},
    {"object.force.measured.mean", When::object_measured, true,
     [](const RunMetrics& m) { return json(m.totals().object_force.mean()); }},
    {"object.force.measured.min", When::object_measured, true,
     [](const RunMetrics& m) { return json(m.totals().object_force_min); }},
    {"object.force.measured.max", When::object_measured, true,
     [](const RunMetrics& m) { return json(m.totals().object_force_max); }},
    {"object.force.relative_error.median", When::object_measured, true,
     [](const RunMetrics& m) { return json(relative_force(m, m.totals().object_force.quantile(0.5))); }},
    {"object.force.relative_error.min", When::object_measured, true,
     [](const RunMetrics& m) { return json(relative_force(m, m.totals().object_force_min)); }},
    {"object.force.relative_error.max", When::object_measured, true,
     [](const RunMetrics& m) { return json(relative_force(m, m.totals().object_force_max)); }},
    {"object.force.relative_error.max_abs", When::object_measured, true,
     [](const RunMetrics& m) {
       const double e_min = relative_force(m, m.totals().object_force_min);
       const double e_max = relative_force(m, m.totals().object_force_max);
       return json(std::max(std::abs(e_min), std::abs(e_max)));
     }},
};

bool exists(When w, const RunMetrics& m) {
  switch (w) {
    case When::always: return true;
    case When::faults: return m.faults().any();
    case When::object: return m.setup().object_type.has_value();
    case When::object_measured: return m.setup().object_type.has_value() && m.totals().object_force.count() > 0;
    case When::self_collision: return !m.setup().self_collision_pairs.empty();
  }
  return false;
}

// summary[a][b][c] for the name "a.b.c"
json& at_path(json& summary, const std::string& name) {
  json* node = &summary;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = name.find('.', start);
    node = &(*node)[name.substr(start, dot == std::string::npos ? std::string::npos : dot - start)];
    if (dot == std::string::npos) return *node;
    start = dot + 1;
  }
}

}  // namespace

const std::vector<std::string>& summary_metrics() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const Figure& f : kFigures)
      if (f.expect) v.emplace_back(f.name);
    return v;
  }();
  return names;
}

RunMetrics::RunMetrics(MetricsSetup setup, const FaultSpec& faults)
    : setup_(std::move(setup)), faults_(faults), push_monitor_(faults) {
  m_.saturated_by_joint.assign(setup_.joint_names.size(), 0);
  const auto n = static_cast<Eigen::Index>(setup_.joint_names.size());
  for (VectorXd* v : {&m_.chatter_sq, &m_.tau_1, &m_.tau_2}) v->setZero(n);
  m_.spring_commanded = setup_.spring_f;
}

void RunMetrics::add(const CycleRecord& r) {
  T& m = m_;
  // the fault channel: counted for every cycle that ran, also one that failed
  m.dropped_packets += (r.fault & kFaultDropped) != 0;
  m.nonfinite_readings += (r.fault & kFaultNonFinite) != 0;
  m.safe_hold_cycles += r.reaction == Reaction::safe_hold;
  m.weak_clamped_cycles += (r.fault & kFaultWeakClamp) != 0;
  m.skipped_cycles += r.skipped;
  m.push_cycles += (r.fault & kFaultPush) != 0;
  if (!r.complete) {
    m.tau_history = 0;
    return;
  }
  add_chatter(r);

  if (r.saturated) {
    ++m.saturated_cycles;
    for (std::size_t i = 0; i < m.saturated_by_joint.size(); ++i) m.saturated_by_joint[i] += r.saturated_joint[i];
  }
  if (r.has_object && r.measure) {
    const double f = r.object.force;
    m.object_force.add(f);
    m.object_force_min = std::min(m.object_force_min, f);
    m.object_force_max = std::max(m.object_force_max, f);
    m.object_slack_cycles += r.object.slack;
    m.spring_commanded = r.spring_f;
  }
  // the band: while the bimanual task is on
  if (r.bimanual) {
    m.max_err_ref = m.max_err_ref.cwiseMax(r.err_ref.cwiseAbs());
    m.max_err_plant = m.max_err_plant.cwiseMax(r.err_plant.cwiseAbs());
    m.outside_ref += r.margin_ref.minCoeff() < 0.0;
    m.outside_plant += r.margin_plant.minCoeff() < 0.0;
    m.max_outside_ref = m.max_outside_ref.cwiseMax(-r.margin_ref);
    m.max_outside_plant = m.max_outside_plant.cwiseMax(-r.margin_plant);
  }
  if (r.solved()) {
    m.relaxed += r.outcome == ik::CycleOutcome::Relaxed;
    if (r.outcome == ik::CycleOutcome::Relaxed)
      for (int i = 0; i < 6; ++i) m.relaxed_by_axis[static_cast<std::size_t>(i)] += r.band_slack[i] != 0.0;
    m.max_band_slack = m.max_band_slack.cwiseMax(r.band_slack.cwiseAbs());
    m.torque_relaxed += r.torque_slack_joint >= 0;
    if (r.torque_slack > m.max_torque_slack) m.max_torque_slack = r.torque_slack, m.max_torque_slack_joint = r.torque_slack_joint;
    m.held += r.outcome == ik::CycleOutcome::Held;
    m.max_iterations = std::max(m.max_iterations, r.iterations);
    m.solve_us.add(r.solve_us);
    m.cycle_us.add(r.cycle_us);
  }
  if (r.has_self_collision) {
    const SelfCollisionFigures& f = r.self_collision;
    if (f.d_ref < m.sc_min_ref) m.sc_min_ref = f.d_ref, m.sc_pair_ref = f.pair_ref, m.sc_time_ref = r.t;
    if (f.d_plant < m.sc_min_plant) m.sc_min_plant = f.d_plant, m.sc_pair_plant = f.pair_plant, m.sc_time_plant = r.t;
    m.sc_contact_cycles += f.contacts > 0;
    m.sc_ref_below_safety += f.d_ref < setup_.self_collision_safety_distance;
    m.sc_max_rows = std::max(m.sc_max_rows, f.rows);
  }
  m.sq_track += (r.X_A.translation() - r.X_des_A.translation()).squaredNorm();
  const VectorXd& ql = setup_.q_low;
  const VectorXd& qh = setup_.q_high;
  m.max_q_violation_ref = std::max({m.max_q_violation_ref, (ql - r.q_ref).maxCoeff(), (r.q_ref - qh).maxCoeff()});
  m.max_q_violation_plant = std::max({m.max_q_violation_plant, (ql - r.q_plant).maxCoeff(), (r.q_plant - qh).maxCoeff()});
  if (r.base_tilt > m.max_base_tilt) m.max_base_tilt = r.base_tilt, m.max_base_tilt_t = r.t;
  push_monitor_.sample(r.t, (r.X_A.translation() - r.X_ref_A.translation()).norm(),
                       (r.X_B.translation() - r.X_ref_B.translation()).norm());
  ++m.cycles;
}

void RunMetrics::add_chatter(const CycleRecord& r) {
  // the torque's second difference: O(τ̈ Δt²) on a smooth command, of the order of τ itself when the
  // loop chatters at the control rate (a skipped or failed cycle restarts the count)
  T& m = m_;
  if (r.skipped || r.tau.size() != m.tau_1.size()) {
    m.tau_history = 0;
    return;
  }
  if (m.tau_history == 2) {
    m.chatter_sq.array() += (r.tau - 2.0 * m.tau_1 + m.tau_2).array().square();
    ++m.chatter_samples;
  }
  m.tau_2 = m.tau_1;
  m.tau_1 = r.tau;
  m.tau_history = std::min(m.tau_history + 1, 2);
}

void RunMetrics::finish(double wall_s, double cpu_s, bool interrupted, const sim::ObjectFigures* object) {
  m_.wall_s = wall_s;
  m_.cpu_s = cpu_s;
  m_.interrupted = interrupted;
  if (object) m_.object = *object;
}

void RunMetrics::write(json& summary) const {
  for (const Figure& f : kFigures)
    if (exists(f.when, *this)) at_path(summary, f.name) = f.value(*this);
}

}  // namespace duet::app
