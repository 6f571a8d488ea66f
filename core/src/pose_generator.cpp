#include "duet/pose_generator.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "duet/error.hpp"
#include "duet/min_jerk.hpp"
#include "duet/so3.hpp"

namespace duet {

// Table I sine: per-axis sine in position and in a world-frame rotation vector θ about the centre.
PoseSample SineGenerator::sample(double t) {
  const double w = 2.0 * M_PI * p_.frequency;
  Vector3d s, c;
  for (int i = 0; i < 3; ++i) {
    s[i] = std::sin(w * t + p_.phase[i]);
    c[i] = std::cos(w * t + p_.phase[i]);
  }
  const Vector3d theta = p_.orientation_amplitude.cwiseProduct(s);
  const Vector3d theta_dot = w * p_.orientation_amplitude.cwiseProduct(c);
  PoseSample out;
  out.X.linear() = so3::exp(theta) * X_c_.linear();
  out.X.translation() = X_c_.translation() + p_.position_amplitude.cwiseProduct(s);
  out.V.head<3>() = w * p_.position_amplitude.cwiseProduct(c);
  out.V.tail<3>() = so3::left_jacobian(theta) * theta_dot;  // d/dt exp(θ) = [J_l(θ) θ̇]× exp(θ)
  return out;
}

MinJerkGenerator::MinJerkGenerator(const Isometry3d& X_start, const Isometry3d& X_end, double duration)
    : X0_(X_start),
      dp_(X_end.translation() - X_start.translation()),
      dphi_(so3::log(X_start.linear().transpose() * X_end.linear())),
      T_(duration) {
  if (!(duration > 0.0)) throw InputError("min_jerk: duration must be > 0");
}

PoseSample MinJerkGenerator::sample(double t) {
  // s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, ds/dt = s'(τ)/T (duet/min_jerk.hpp; 0 before and after the motion)
  const double tau = t / T_;
  const double s = min_jerk_blend(tau);
  const double s_dot = min_jerk_blend_rate(tau) / T_;
  PoseSample out;
  out.X.translation() = X0_.translation() + s * dp_;
  out.X.linear() = X0_.linear() * so3::exp(s * dphi_);
  out.V.head<3>() = s_dot * dp_;
  // R = R0 exp(s φ): body rate s_dot φ (exp(sφ) commutes with φ), world rate R0 s_dot φ
  out.V.tail<3>() = X0_.linear() * (s_dot * dphi_);
  return out;
}

ReplayGenerator::ReplayGenerator(std::vector<WristSample> samples, double filter_time_constant,
                                 const Isometry3d& X_offset)
    : samples_(std::move(samples)), T_f_(filter_time_constant), X_offset_(X_offset) {
  if (samples_.size() < 2) throw InputError("replay: a trajectory needs at least two samples");
  if (!(T_f_ >= 0.0)) throw InputError("replay: filter time constant must be >= 0");
}

void ReplayGenerator::reset() {
  cursor_ = 0;
  started_ = false;
}

Isometry3d ReplayGenerator::interpolate(double t, Vector6d& V_raw) {
  const double t_rec = samples_.front().t + t;
  // advance the cursor: samples_[cursor_].t <= t_rec < samples_[cursor_ + 1].t
  while (cursor_ + 2 < samples_.size() && samples_[cursor_ + 1].t <= t_rec) ++cursor_;
  while (cursor_ > 0 && samples_[cursor_].t > t_rec) --cursor_;
  const WristSample& a = samples_[cursor_];
  const WristSample& b = samples_[cursor_ + 1];
  const double h = b.t - a.t;
  const double alpha = std::clamp((t_rec - a.t) / h, 0.0, 1.0);
  const bool inside = t_rec >= samples_.front().t && t_rec <= samples_.back().t;
  Isometry3d X_rec = Isometry3d::Identity();
  X_rec.translation() = a.p + alpha * (b.p - a.p);
  X_rec.linear() = a.q.slerp(alpha, b.q).toRotationMatrix();
  const Matrix3d R_off = X_offset_.linear();
  if (inside) {
    V_raw.head<3>() = R_off * (b.p - a.p) / h;
    V_raw.tail<3>() = R_off * (a.q.toRotationMatrix() * so3::log(a.q.toRotationMatrix().transpose() *
                                                                   b.q.toRotationMatrix())) / h;
  } else {
    V_raw.setZero();  // held at the ends
  }
  return X_offset_ * X_rec;
}

PoseSample ReplayGenerator::sample(double t) {
  Vector6d V_raw;
  const Isometry3d X_raw = interpolate(t, V_raw);
  PoseSample out;
  if (T_f_ <= 0.0) {
    out.X = X_raw;
    out.V = V_raw;
    return out;
  }
  if (!started_) {
    X_filt_ = X_raw;
    started_ = true;
    t_prev_ = t;
  }
  // first-order low-pass: ẏ = (x − y)/T_f, integrated exactly over the step for a held input
  const double dt = std::max(0.0, t - t_prev_);
  t_prev_ = t;
  const double k = 1.0 - std::exp(-dt / T_f_);
  const Vector3d e_p = X_raw.translation() - X_filt_.translation();
  const Vector3d e_o = so3::log(X_raw.linear() * X_filt_.linear().transpose());
  X_filt_.translation() += k * e_p;
  X_filt_.linear() = so3::exp(k * e_o) * X_filt_.linear();
  out.X = X_filt_;
  out.V.head<3>() = (X_raw.translation() - X_filt_.translation()) / T_f_;
  out.V.tail<3>() = so3::log(X_raw.linear() * X_filt_.linear().transpose()) / T_f_;
  return out;
}

std::vector<WristSample> read_wrist_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the trajectory file");
  static const char* kColumns[] = {"t", "px", "py", "pz", "qw", "qx", "qy", "qz"};
  std::vector<WristSample> out;
  std::string line;
  int line_no = 0;
  bool header_seen = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (!header_seen) {  // the header names the columns
      header_seen = true;
      if (line.find_first_not_of(" ,0123456789.eE+-") != std::string::npos) continue;
    }
    double v[8];
    int col = 0;
    std::size_t pos = 0;
    const std::string where = path + ":" + std::to_string(line_no);
    while (true) {
      std::size_t end = line.find(',', pos);
      std::string cell = line.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
      const auto first = cell.find_first_not_of(" \t");
      const auto last = cell.find_last_not_of(" \t");
      cell = first == std::string::npos ? "" : cell.substr(first, last - first + 1);
      // the place is path:line and the column's name; the character column goes into the text
      const std::string column = "column " + std::to_string(pos + 1 + (first == std::string::npos ? 0 : first));
      if (col >= 8) {
        const std::size_t cells = 1 + static_cast<std::size_t>(std::count(line.begin(), line.end(), ','));
        throw InputError(where, "", "expected 8 columns (t, px, py, pz, qw, qx, qy, qz), found " + std::to_string(cells) +
                                        " (the 9th at " + column + ")");
      }
      double x = 0.0;
      const auto [ptr, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), x);
      if (cell.empty() || ec != std::errc() || ptr != cell.data() + cell.size())
        throw InputError(where, kColumns[col], (cell.empty() ? std::string("empty cell") : "'" + cell + "' is not a number") +
                                                   " at " + column + " (expected a finite number)");
      if (!std::isfinite(x))
        throw InputError(where, kColumns[col], "'" + cell + "' at " + column + " is not finite (expected a finite number)");
      v[col++] = x;
      if (end == std::string::npos) break;
      pos = end + 1;
    }
    if (col != 8)
      throw InputError(where, "", "expected 8 columns (t, px, py, pz, qw, qx, qy, qz), found " + std::to_string(col));
    // [NUMERIC] 1 µs apart at least, positions within 1 km: the velocity (b.p − a.p)/h stays finite
    if (!out.empty() && v[0] > out.back().t && v[0] - out.back().t < 1e-6) {
      std::ostringstream what;
      what.precision(12);
      what << "time step " << v[0] - out.back().t << " s after t = " << out.back().t << " (expected at least 1e-06 s)";
      throw InputError(where, "t", what.str());
    }
    for (int k = 1; k < 4; ++k)
      if (std::abs(v[k]) > 1e3) {
        std::ostringstream what;
        what << "position " << v[k] << " m (expected |" << kColumns[k] << "| <= 1000 m)";
        throw InputError(where, kColumns[k], what.str());
      }
    if (!out.empty() && !(v[0] > out.back().t)) {
      std::ostringstream what;
      what.precision(12);
      what << "time must increase strictly: t = " << v[0] << " after t = " << out.back().t << " on the row before";
      throw InputError(where, "t", what.str());
    }
    // stableNorm: |q|² of a component near 1e308 overflows, and q / inf would be a zero quaternion
    Eigen::Vector4d c(v[4], v[5], v[6], v[7]);
    const double norm = c.stableNorm();
    if (!(norm >= 1e-9)) throw InputError(where, "", "the quaternion is zero (qw = qx = qy = qz = 0; expected a unit quaternion)");
    c /= norm;
    const Quaterniond q(c[0], c[1], c[2], c[3]);
    out.push_back({v[0], Vector3d(v[1], v[2], v[3]), q});
  }
  if (out.size() < 2)
    throw InputError(path, "", "a trajectory needs at least two rows of t, px, py, pz, qw, qx, qy, qz, found " +
                                   std::to_string(out.size()));
  return out;
}

}  // namespace duet
