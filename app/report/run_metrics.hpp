#pragma once
// The run's figures, fed one cycle record at a time, and the summary.json they make. Every figure
// is one row of a table (run_metrics.cpp): its dotted name in the summary, when it exists (always,
// with faults, with an object, with measured object forces), whether an expect: line may name it,
// and how it is written from the totals. The summary's figures and summary_metrics() both come
// from that table. Fixed memory: histograms, not samples (a 1,000 s run's is a 10 s run's).

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "cycle_record.hpp"
#include "fault_spec.hpp"
#include "push_monitor.hpp"
#include "stats.hpp"
#include "summary_figures.hpp"

namespace duet::app {

struct MetricsSetup {
  std::string scenario, mode;  // the summary's names (mode: the scenario's ik.mode)
  std::string method;          // ik.method (weighted where mode says task)
  double dt = 0.001;
  std::optional<std::string> object_type;  // the scene object, if any
  std::vector<std::string> joint_names;    // QP joints, for the saturation counts
  VectorXd q_low, q_high;                  // joint limits
  VectorXd tau_max;                        // the actuators' rated torques (chatter's scale)
  Vector6d tolerance = Vector6d::Zero();   // Δd of the band
  Vector6d spring_f = Vector6d::Zero();    // the commanded spring force before any phase
  // the self-collision pairs' names ("link_a/link_b"), when the run monitors self-collision
  std::vector<std::string> self_collision_pairs;
  double self_collision_safety_distance = 0.0;  // d_s, m
};

class RunMetrics {
 public:
  // `faults` must outlive the metrics
  RunMetrics(MetricsSetup setup, const FaultSpec& faults);

  // One cycle: its fault bits always, everything else when the cycle completed. Allocates nothing.
  void add(const CycleRecord& r);
  // after the last cycle: the loop's wall and CPU time (every thread's), whether a signal stopped
  // it, the object's last figures
  void finish(double wall_s, double cpu_s, bool interrupted, const sim::ObjectFigures* object);
  // every figure of the table that exists for this run, into `summary`
  void write(nlohmann::json& summary) const;

  // the running totals the figures are written from
  struct Totals {
    std::int64_t cycles = 0;
    Vector6d max_err_ref = Vector6d::Zero(), max_err_plant = Vector6d::Zero();
    std::int64_t outside_ref = 0, outside_plant = 0;  // samples outside the band, bimanual on
    std::int64_t relaxed = 0, held = 0;
    // the relaxed cycles per band axis (the axis's slack ≠ 0), the largest |slack| per axis, and how
    // far outside the band the reference and the plant went per axis (0 = never outside)
    std::array<std::int64_t, 6> relaxed_by_axis{};
    Vector6d max_band_slack = Vector6d::Zero();
    // the relaxed cycles that moved a T-N row, the largest |slack| (N·m) and its joint (−1: none)
    std::int64_t torque_relaxed = 0;
    double max_torque_slack = 0.0;
    int max_torque_slack_joint = -1;
    Vector6d max_outside_ref = Vector6d::Zero(), max_outside_plant = Vector6d::Zero();
    int max_iterations = 0;
    LogHistogram solve_us, cycle_us;
    double sq_track = 0.0;  // Σ ‖p_A − p_des,A‖²
    double max_q_violation_ref = 0.0, max_q_violation_plant = 0.0;
    double max_base_tilt = 0.0, max_base_tilt_t = 0.0;  // rad, s: the plant base's largest tilt
    std::int64_t saturated_cycles = 0;             // the stabilizer's torque hit the T-N curve
    std::vector<std::int64_t> saturated_by_joint;  // ... on joint i
    // chatter: Σ (τ_k − 2τ_{k−1} + τ_{k−2})² per joint over `chatter_samples` runs of three
    // consecutive completed cycles, and the two torques before
    VectorXd chatter_sq, tau_1, tau_2;
    std::int64_t chatter_samples = 0;
    int tau_history = 0;  // completed cycles in a row, up to 2
    std::int64_t dropped_packets = 0, nonfinite_readings = 0, safe_hold_cycles = 0, skipped_cycles = 0;
    std::int64_t weak_clamped_cycles = 0, push_cycles = 0;
    LogHistogram object_force;  // N, over the measured phases
    double object_force_min = std::numeric_limits<double>::infinity(), object_force_max = 0.0;
    std::int64_t object_slack_cycles = 0;
    Vector6d spring_commanded = Vector6d::Zero();
    double wall_s = 0.0, cpu_s = 0.0;
    bool interrupted = false;
    // self-collision: the smallest distance and its pair (reference, plant), the cycles with MuJoCo
    // self-contacts, the most rows the block gave
    double sc_min_ref = std::numeric_limits<double>::infinity(), sc_min_plant = std::numeric_limits<double>::infinity();
    int sc_pair_ref = -1, sc_pair_plant = -1;
    double sc_time_ref = 0.0, sc_time_plant = 0.0;
    std::int64_t sc_contact_cycles = 0, sc_ref_below_safety = 0;
    int sc_max_rows = 0;
    sim::ObjectFigures object;
  };
  const Totals& totals() const { return m_; }
  const MetricsSetup& setup() const { return setup_; }
  const FaultSpec& faults() const { return faults_; }
  const PushMonitor& pushes() const { return push_monitor_; }

 private:
  void add_chatter(const CycleRecord& r);
  MetricsSetup setup_;
  const FaultSpec& faults_;
  PushMonitor push_monitor_;
  Totals m_;
};

}  // namespace duet::app
