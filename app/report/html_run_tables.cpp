#include "html_run_tables.hpp"

#include <vector>

#include "expect.hpp"
#include "html_page.hpp"

namespace duet::app {

using json = nlohmann::json;

namespace {

std::string row(const std::string& name, const std::string& value, const std::string& unit = "") {
  return "<tr><th>" + html::escape(name) + "</th><td>" + html::escape(value) + "</td><td>" + html::escape(unit) +
         "</td></tr>\n";
}

// the smallest band margin over the run, per axis: tolerance − max |error| (negative: outside)
std::string margin_text(const json& summary, const std::string& where) {
  const json* tol = find_figure(summary, "tolerance");
  const json* err = find_figure(summary, "relative_error." + where + ".max_abs");
  if (!tol || !err || tol->size() != 6 || err->size() != 6) return "—";
  std::string s;
  for (std::size_t i = 0; i < 6; ++i) {
    const double m = (*tol)[i].get<double>() - (*err)[i].get<double>();
    s += (i ? ", " : "") + html::number(i < 3 ? 1e3 * m : m, 4);
  }
  return "[" + s + "]";
}

void figure_row(std::string& t, const json& summary, const std::string& path, const std::string& label,
                const std::string& unit) {
  if (const json* v = find_figure(summary, path)) t += row(label, html::value_text(*v), unit);
}

// every leaf of the summary (but the verdict), by dotted path
void flatten(const json& node, const std::string& path, std::string& out) {
  if (node.is_object()) {
    for (const auto& [key, value] : node.items())
      if (!(path.empty() && (key == "verdict"))) flatten(value, path.empty() ? key : path + "." + key, out);
    return;
  }
  bool scalars = !node.is_array();
  if (node.is_array()) {
    scalars = true;
    for (const json& x : node) scalars = scalars && !x.is_structured();
  }
  out += row(path, scalars ? html::value_text(node) : node.dump());
}

}  // namespace

std::string verdict_table(const json& summary) {
  const json verdict = summary.value("verdict", json::array());
  if (verdict.empty()) return "<p>The scenario has no expect: lines.</p>\n";
  std::string t = "<table class=\"verdict\"><thead><tr><th>expect</th><th>where</th><th>value</th><th>bound</th>"
                  "<th>verdict</th></tr></thead><tbody>\n";
  for (const json& v : verdict) {
    const bool pass = v.value("pass", false);
    t += std::string("<tr class=\"expect-row ") + (pass ? "pass" : "fail") + "\" data-pass=\"" + (pass ? "true" : "false") +
         "\"><td class=\"expect\"><code>" + html::escape(v.value("expect", "")) + "</code>";
    if (v.contains("note")) t += "<div class=\"note\">" + html::escape(v["note"].get<std::string>()) + "</div>";
    t += "</td><td>" + html::escape(v.value("where", "")) + "</td><td>" + html::escape(html::value_text(v.value("value", json()))) +
         "</td><td>" + html::escape(html::value_text(v.value("bound", json()))) + "</td><td class=\"verdict-cell\">" +
         (pass ? "pass" : "FAIL") + "</td></tr>\n";
  }
  return t + "</tbody></table>\n";
}

std::string figure_tables(const json& summary) {
  std::string t = "<table class=\"figures\"><tbody>\n";
  t += row("smallest band margin, reference (x y z, rx ry rz)", margin_text(summary, "reference"), "mm, deg");
  t += row("smallest band margin, plant (x y z, rx ry rz)", margin_text(summary, "plant"), "mm, deg");
  // the key figures: summary.json name, label, unit
  static const char* const key_figures[][3] = {
      {"tolerance", "tolerance Δd", "m, deg"},
      {"samples_outside_band.reference", "samples outside the band, reference", ""},
      {"samples_outside_band.plant", "samples outside the band, plant", ""},
      {"qp.solve_us.median", "QP solve time, median", "µs"},
      {"qp.solve_us.p99", "QP solve time, p99", "µs"},
      {"qp.solve_us.max", "QP solve time, max", "µs"},
      {"qp.relaxed_cycles", "relaxed cycles (band slack)", ""},
      {"qp.held_cycles", "held cycles", ""},
      {"qp.max_iterations", "QP iterations, max", ""},
      {"stabilizer.saturated_cycles", "cycles on the T-N curve (stabilizer)", ""},
      {"tracking.primary_rms_position", "primary hand tracking, RMS", "m"},
      {"joint_limits.max_violation_plant", "joint limit violation, plant", "rad"},
      {"realtime_factor", "real-time factor", ""}};
  for (const auto& [name, label, unit] : key_figures) figure_row(t, summary, name, label, unit);
  if (summary.contains("faults") && summary["faults"].is_object())
    for (const auto& [key, value] : summary["faults"].items())
      if (!value.is_structured()) t += row("faults." + key, html::value_text(value));
  if (summary.contains("object") && summary["object"].is_object()) {
    figure_row(t, summary, "object.force.commanded", "object force, commanded", "N");
    figure_row(t, summary, "object.force.measured.median", "object force, measured median", "N");
    figure_row(t, summary, "object.torn", "object torn", "");
    figure_row(t, summary, "object.dropped", "object dropped", "");
  }
  t += "</tbody></table>\n<details><summary>Every figure of summary.json</summary><table class=\"figures all\"><tbody>\n";
  flatten(summary, "", t);
  return t + "</tbody></table></details>\n";
}

}  // namespace duet::app
