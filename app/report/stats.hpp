#pragma once
// Fixed-memory statistics for a run's summary: a log-spaced histogram gives medians and p99 of
// per-cycle times without storing every sample (the memory of a 1,000 s run is that of a 10 s run).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace duet::app {

// Quantiles of positive samples in [1e-3, 1e6) (e.g. microseconds) to within 0.5 % (bins grow by 1 %).
class LogHistogram {
 public:
  void add(double x) {
    ++count_;
    max_ = std::max(max_, x);
    min_ = std::min(min_, x);
    sum_ += x;
    bins_[bin(x)]++;
  }
  std::uint64_t count() const { return count_; }
  double max() const { return count_ ? max_ : 0.0; }
  double mean() const { return count_ ? sum_ / static_cast<double>(count_) : 0.0; }
  // the q-quantile (0 ≤ q ≤ 1): the geometric centre of the bin holding it, within the samples'
  // own [min, max] (a bin's centre can lie outside them when they all fall in one or two bins)
  double quantile(double q) const {
    if (!count_) return 0.0;
    const auto target = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_)));
    std::uint64_t seen = 0;
    for (int i = 0; i < kBins; ++i) {
      seen += bins_[static_cast<std::size_t>(i)];
      if (seen >= std::max<std::uint64_t>(target, 1)) return std::clamp(kMin * std::pow(kRatio, i + 0.5), min_, max_);
    }
    return max_;
  }

 private:
  static constexpr double kMin = 1e-3, kRatio = 1.01;
  static constexpr int kBins = 2084;  // log(1e9) / log(1.01) ≈ 2083
  static int bin(double x) {
    if (!(x > kMin)) return 0;
    const int b = static_cast<int>(std::log(x / kMin) / std::log(kRatio));
    return std::clamp(b, 0, kBins - 1);
  }
  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  double max_ = 0.0, sum_ = 0.0, min_ = std::numeric_limits<double>::infinity();
};

}  // namespace duet::app
