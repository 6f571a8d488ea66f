#include "expect.hpp"

#include <cstdio>
#include <string>
#include <vector>

#include "summary_figures.hpp"

namespace duet::app {

using json = nlohmann::json;

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  return read_scenario(path, overrides, summary_metrics());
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

namespace {

// A failed line about the band, in a run whose band the IK relaxed: why, in the verdict's words —
// which axes the relaxed cycles moved, how far the reference went outside, and the T-N rows' share
std::string relaxation_note(const json& summary, const std::string& metric) {
  const bool about_band = metric.rfind("samples_outside_band", 0) == 0 || metric.rfind("relative_error", 0) == 0;
  const json* relaxed = find_figure(summary, "qp.relaxed_cycles");
  const json* by_axis = find_figure(summary, "qp.relaxed_cycles_by_axis");
  const json* outside = find_figure(summary, "relative_error.reference.max_outside");
  if (!about_band || !relaxed || !relaxed->is_number_integer() || relaxed->get<long long>() == 0 || !by_axis ||
      !outside || by_axis->size() != 6 || outside->size() != 6)
    return {};
  static const char* axes[] = {"x", "y", "z", "rx", "ry", "rz"};
  std::string note = "the band was relaxed on " + std::to_string(relaxed->get<long long>()) +
                     " infeasible cycles (joint limits, T-N and the band could not all hold)";
  char buf[160];
  std::string left, slack;
  for (std::size_t i = 0; i < 6; ++i) {
    const double out = (*outside)[i].get<double>();
    if (out > 0.0) {
      std::snprintf(buf, sizeof buf, "%s%s by up to %.3g %s", left.empty() ? "" : ", ", axes[i],
                    i < 3 ? out * 1e3 : out, i < 3 ? "mm" : "deg");
      left += buf;
    }
    const long long n = (*by_axis)[i].get<long long>();
    if (n > 0) slack += std::string(slack.empty() ? "" : ", ") + axes[i] + " " + std::to_string(n);
  }
  note += left.empty() ? "; the reference stayed inside" : "; the reference left it on " + left;
  if (!slack.empty()) note += " (cycles with slack per row: " + slack + ")";
  const json* tn_cycles = find_figure(summary, "qp.torque_slack.cycles");
  const json* tn_max = find_figure(summary, "qp.torque_slack.max_abs");
  const json* tn_joint = find_figure(summary, "qp.torque_slack.joint");
  if (tn_cycles && tn_cycles->is_number_integer() && tn_cycles->get<long long>() > 0 && tn_max &&
      tn_max->is_number() && tn_joint && tn_joint->is_string()) {
    std::snprintf(buf, sizeof buf, "; T-N rows moved on %lld of them, by up to %.3g N m (%s)",
                  tn_cycles->get<long long>(), tn_max->get<double>(), tn_joint->get<std::string>().c_str());
    note += buf;
  }
  note += '.';
  return note;
}

// a failed claim about the plant in a run where the robot fell: the base leaned past kTipped
// [NUMERIC] 0.3 rad (17°): E1 as shipped leans 2.3 mrad and its variants at most 0.10 rad (a wheel
// off the floor, docs/fidelity.md); a robot that falls passes 1 rad within a second
constexpr double kTipped = 0.3;
std::string tip_note(const json& summary, const std::string& metric) {
  const bool about_plant = metric.find("plant") != std::string::npos || metric.rfind("stabilizer", 0) == 0;
  const json* tilt = find_figure(summary, "base.max_tilt");
  const json* when = find_figure(summary, "base.max_tilt_time");
  if (!about_plant || !tilt || !tilt->is_number() || tilt->get<double>() <= kTipped || !when || !when->is_number())
    return {};
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "the robot tipped over: its base leaned %.2f rad from the vertical at t = %.2f s (nothing in the "
                "controller models balance)",
                tilt->get<double>(), when->get<double>());
  return buf;
}

}  // namespace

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
    // why a claim failed: the band's relaxation and a fall both, when both happened (a fall often
    // follows infeasible cycles)
    if (!pass && note.empty()) {
      note = relaxation_note(summary, e.metric);
      const std::string tip = tip_note(summary, e.metric);
      if (!tip.empty()) note += (note.empty() ? "" : " ") + tip;
    }
    if (!note.empty()) line["note"] = note;
    all = all && pass;
    verdict.push_back(line);
  }
  summary["verdict"] = verdict;
  summary["pass"] = all;
  return all;
}

}  // namespace duet::app
