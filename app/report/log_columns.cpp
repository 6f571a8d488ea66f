#include "log_columns.hpp"

#include <cassert>

#include "duet/so3.hpp"

namespace duet::app {
namespace {

// the six columns of a pose or a 6-vector: <prefix>_x ... <prefix>_rz
std::vector<std::string> six(const std::string& prefix) {
  std::vector<std::string> names;
  for (const char* a : {"x", "y", "z", "rx", "ry", "rz"}) names.push_back(prefix + "_" + a);
  return names;
}

void pose6(CsvLog& log, const Isometry3d& X) {
  log.values(X.translation());
  log.values(so3::log(X.linear()));
}

}  // namespace

std::vector<LogColumns> log_columns(const LogLayout& layout) {
  using R = const CycleRecord&;
  using L = CsvLog&;
  std::vector<LogColumns> t{
      {{"t"}, [](R r, L log) { log.value(r.t); }},
      {{"phase"}, [](R r, L log) { log.value(r.phase); }},
      {six("des_r"), [](R r, L log) { pose6(log, r.X_des_A); }},
      {six("des_l"), [](R r, L log) { pose6(log, r.X_des_B); }},
      {six("ref_r"), [](R r, L log) { pose6(log, r.X_ref_A); }},
      {six("ref_l"), [](R r, L log) { pose6(log, r.X_ref_B); }},
      {six("meas_r"), [](R r, L log) { pose6(log, r.X_A); }},
      {six("meas_l"), [](R r, L log) { pose6(log, r.X_B); }},
      {six("err_ref"), [](R r, L log) { log.values(r.err_ref); }},
      {six("err_plant"), [](R r, L log) { log.values(r.err_plant); }},
      {six("margin_ref"), [](R r, L log) { log.values(r.margin_ref); }},
      {six("margin_plant"), [](R r, L log) { log.values(r.margin_plant); }},
      // no controller ran on a skipped cycle: the IK's report is the previous cycle's, so none of it
      {{"qp_status", "outcome", "qp_iterations", "qp_active"}, [](R r, L log) {
         log.value(r.skipped ? -1 : static_cast<int>(r.qp_status));
         log.value(r.skipped ? -1 : static_cast<int>(r.outcome));
         log.value(r.skipped ? 0 : r.iterations);
         log.value(r.skipped ? -1 : r.active);
       }},
      // a relaxed cycle's slack on each band row (m/s², rad/s² of d̈), 0 when solved
      {six("slack"), [](R r, L log) {
         if (r.skipped) log.values(Vector6d::Zero());
         else log.values(r.band_slack);
       }},
      // ... and the largest on the T-N rows (N·m of M q̈), 0 when solved
      {{"slack_tau"}, [](R r, L log) { log.value(r.skipped ? 0.0 : r.torque_slack); }}};
  if (layout.timing)
    t.push_back({{"qp_solve_us", "cycle_us"}, [](R r, L log) {
                   log.value(r.skipped ? 0.0 : r.solve_us);
                   log.value(r.skipped ? 0.0 : r.cycle_us);
                 }});
  t.push_back({{"fault", "reaction"}, [](R r, L log) {
                 log.value(static_cast<int>(r.fault));
                 log.value(static_cast<int>(r.reaction));
               }});
  t.push_back({{"base_tilt"}, [](R r, L log) { log.value(r.base_tilt); }});
  LogColumns tau{{}, [](R r, L log) { log.values(r.tau); }};
  for (const std::string& j : layout.qp_joints) tau.names.push_back("tau_" + j);
  t.push_back(std::move(tau));
  if (layout.joint_speeds) {
    LogColumns qd{{}, [](R r, L log) { log.values(r.qd_plant); }};
    for (const std::string& j : layout.qp_joints) qd.names.push_back("qd_" + j);
    t.push_back(std::move(qd));
  }
  if (layout.joint_positions) {
    LogColumns q{{}, [](R r, L log) {
                   log.values(r.q_ref);
                   log.values(r.q_plant);
                 }};
    for (const char* prefix : {"qref_", "q_"})
      for (const std::string& j : layout.qp_joints) q.names.push_back(prefix + j);
    t.push_back(std::move(q));
  }
  if (layout.object)
    t.push_back({{"obj_force", "obj_force_raw", "obj_displacement", "obj_grasped", "obj_slack", "obj_torn",
                  "obj_dropped"},
                 [](R r, L log) {
                   const sim::ObjectFigures& of = r.object;
                   log.value(of.force);
                   log.value(of.force_raw);
                   log.value(of.displacement);
                   log.value(static_cast<int>(of.grasped));
                   log.value(static_cast<int>(of.slack));
                   log.value(static_cast<int>(of.torn));
                   log.value(static_cast<int>(of.dropped));
                 }});
  if (layout.self_collision)
    t.push_back({{"sc_d_ref", "sc_pair_ref", "sc_d_plant", "sc_pair_plant", "sc_contacts", "sc_rows"},
                 [](R r, L log) {
                   const SelfCollisionFigures& f = r.self_collision;
                   log.value(f.d_ref);
                   log.value(f.pair_ref);
                   log.value(f.d_plant);
                   log.value(f.pair_plant);
                   log.value(f.contacts);
                   log.value(f.rows);
                 }});
  return t;
}

void RunLog::open(const std::string& path, const LogLayout& layout) {
  table_ = log_columns(layout);
  std::vector<std::string> header;
  for (const LogColumns& c : table_) header.insert(header.end(), c.names.begin(), c.names.end());
  csv_.open(path, header);
}

bool RunLog::write(const CycleRecord& r) {
  for (const LogColumns& c : table_) {
    [[maybe_unused]] const int before = csv_.cells();
    c.write(r, csv_);
    assert(csv_.cells() - before == static_cast<int>(c.names.size()) && "a getter wrote other than its columns");
  }
  return csv_.end_row();
}

}  // namespace duet::app
