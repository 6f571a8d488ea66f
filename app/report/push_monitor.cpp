#include "push_monitor.hpp"

#include <algorithm>

namespace duet::app {

void PushMonitor::sample(double t, double error_right, double error_left) {
  for (std::size_t i = 0; i < spec_.pushes.size(); ++i) {
    const Push& u = spec_.pushes[i];
    Figures& f = figures_[i];
    const double e = u.hand == sim::Hand::right ? error_right : error_left;
    const double end = u.start + u.duration;
    if (t < u.start) {
      if (t >= u.start - 0.5) f.baseline = std::max(f.baseline, e);
      continue;
    }
    if (f.recovery_time) continue;
    if (e > f.excursion) {
      f.excursion = e;
      f.excursion_time = t;
    }
    if (t < end) continue;
    // recovered: back under the baseline + 1 mm and staying there for 0.1 s
    double& since = below_since_[i];
    if (e <= f.baseline + 1e-3) {
      if (since < 0.0) since = t;
      if (t - since >= 0.1) f.recovery_time = since - end;
    } else {
      since = -1.0;
    }
  }
}

}  // namespace duet::app
