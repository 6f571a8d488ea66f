#pragma once
// The figures of a run's pushes (faults.push): how far the pushed hand left its reference and when
// it came back.

#include <optional>
#include <vector>

#include "fault_spec.hpp"

namespace duet::app {

// Excursion and recovery of the pushed hand: ‖p_plant − p_ref‖ of that hand around each push.
class PushMonitor {
 public:
  explicit PushMonitor(const FaultSpec& spec)
      : spec_(spec), figures_(spec.pushes.size()), below_since_(spec.pushes.size(), -1.0) {}
  // t is the time of the sample (after the step); errors per hand, m
  void sample(double t, double error_right, double error_left);
  struct Figures {
    double baseline = 0.0;   // max error over the 0.5 s before the push
    double excursion = 0.0;  // max error from the push's start until recovery
    double excursion_time = 0.0;
    std::optional<double> recovery_time;  // s after the push's end: error back under baseline + 1 mm for 0.1 s
  };
  const std::vector<Figures>& figures() const { return figures_; }

 private:
  const FaultSpec& spec_;
  std::vector<Figures> figures_;
  std::vector<double> below_since_;  // per push: since when the error is back under its threshold (< 0: not)
};

}  // namespace duet::app
