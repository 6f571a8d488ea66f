#include "run_metrics.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>

namespace duet::app {
namespace {

using json = nlohmann::json;
using T = RunMetrics::Totals;
constexpr double kRad2Deg = 180.0 / M_PI;

// a 6-vector [m, m, m, rad, rad, rad] as reported: [m, m, m, deg, deg, deg]
json report_units(Vector6d v) {
  v.tail<3>() *= kRad2Deg;
  json a = json::array();
  for (int i = 0; i < 6; ++i) a.push_back(v[i]);
  return a;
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

double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: kB
}

enum class When { always, faults, object, object_measured };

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
    {"tolerance", When::always, true, [](const RunMetrics& m) { return report_units(m.setup().tolerance); }},
    {"relative_error.reference.max_abs", When::always, true,
     [](const RunMetrics& m) { return report_units(m.totals().max_err_ref); }},
    {"relative_error.plant.max_abs", When::always, true,
     [](const RunMetrics& m) { return report_units(m.totals().max_err_plant); }},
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
    {"stabilizer.saturated_cycles", When::always, true, [](const RunMetrics& m) { return json(m.totals().saturated_cycles); }},
    {"stabilizer.saturated_cycles_by_joint", When::always, false, saturated_by_joint},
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
  if (!r.complete) return;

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
  }
  if (r.solved()) {
    m.relaxed += r.outcome == ik::CycleOutcome::Relaxed;
    m.held += r.outcome == ik::CycleOutcome::Held;
    m.max_iterations = std::max(m.max_iterations, r.iterations);
    m.solve_us.add(r.solve_us);
    m.cycle_us.add(r.cycle_us);
  }
  m.sq_track += (r.X_A.translation() - r.X_des_A.translation()).squaredNorm();
  const VectorXd& ql = setup_.q_low;
  const VectorXd& qh = setup_.q_high;
  m.max_q_violation_ref = std::max({m.max_q_violation_ref, (ql - r.q_ref).maxCoeff(), (r.q_ref - qh).maxCoeff()});
  m.max_q_violation_plant = std::max({m.max_q_violation_plant, (ql - r.q_plant).maxCoeff(), (r.q_plant - qh).maxCoeff()});
  push_monitor_.sample(r.t, (r.X_A.translation() - r.X_ref_A.translation()).norm(),
                       (r.X_B.translation() - r.X_ref_B.translation()).norm());
  ++m.cycles;
}

void RunMetrics::finish(double wall_s, bool interrupted, const sim::ObjectFigures* object) {
  m_.wall_s = wall_s;
  m_.interrupted = interrupted;
  if (object) m_.object = *object;
}

void RunMetrics::write(json& summary) const {
  for (const Figure& f : kFigures)
    if (exists(f.when, *this)) at_path(summary, f.name) = f.value(*this);
}

}  // namespace duet::app
