// report.html of one run (html_report.hpp): verdict, key figures, decimated time series, video.

#include "html_report.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "duet/actuator.hpp"
#include "duet/error.hpp"
#include "expect.hpp"
#include "html_page.hpp"
#include "html_run_tables.hpp"
#include "log_table.hpp"

namespace duet::app {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

const char* const kAxes[6] = {"x", "y", "z", "rx", "ry", "rz"};
constexpr double kDeg2Rad = M_PI / 180.0;

// one chart: its series are indices into the page's series list
struct Chart {
  std::string id, title, unit;
  std::vector<std::string> labels;
  std::vector<std::size_t> series;
  std::vector<double> hlines;  // horizontal lines (the band, a limit, a commanded value)
  std::string note;
};

// the series a run's charts draw, computed from the log's columns
struct SeriesSet {
  std::vector<std::vector<double>> values;
  std::size_t add(std::vector<double> v) {
    values.push_back(std::move(v));
    return values.size() - 1;
  }
};

std::vector<double> column(const LogTable& log, const std::string& name) {
  const int c = log.find(name);
  return c < 0 ? std::vector<double>(log.rows, std::nan("")) : log.values[static_cast<std::size_t>(c)];
}

// |a − b| of two logged positions (<a>_x.._z, <b>_x.._z), in mm
std::vector<double> distance_mm(const LogTable& log, const std::string& a, const std::string& b) {
  std::vector<double> d(log.rows, 0.0);
  for (const char* ax : {"x", "y", "z"}) {
    const std::vector<double> pa = column(log, a + "_" + ax), pb = column(log, b + "_" + ax);
    for (std::size_t i = 0; i < log.rows; ++i) d[i] += (pa[i] - pb[i]) * (pa[i] - pb[i]);
  }
  for (double& x : d) x = 1e3 * std::sqrt(x);
  return d;
}

// the relative error per axis as a fraction of its tolerance (the band is ±1), blank in the phases
// without the bimanual task (no band: the summary's figures leave them out too)
Chart band_chart(const LogTable& log, const json& summary, const std::vector<bool>& bimanual, const std::string& where,
                 SeriesSet& s) {
  const std::vector<double> phase = column(log, "phase");
  const std::string prefix = where == "reference" ? "err_ref" : "err_plant";
  Chart c{"band_" + where, "Relative error at the " + where + " / tolerance (band: ±1)", "d − d* over Δd", {}, {}, {-1, 1}, {}};
  const json& tol = summary["tolerance"];  // m, m, m, deg, deg, deg
  for (int a = 0; a < 6; ++a) {
    std::vector<double> e = column(log, prefix + "_" + kAxes[a]);
    const double t = tol[static_cast<std::size_t>(a)].get<double>() * (a < 3 ? 1.0 : kDeg2Rad);
    for (std::size_t i = 0; i < e.size(); ++i) {
      const double p = phase[i];
      const bool on = bimanual.empty() || !(p >= 0 && p < static_cast<double>(bimanual.size())) ||
                      bimanual[static_cast<std::size_t>(p)];
      e[i] = on ? e[i] / t : std::nan("");
    }
    c.labels.push_back(kAxes[a]);
    c.series.push_back(s.add(std::move(e)));
  }
  return c;
}

Chart tracking_chart(const LogTable& log, SeriesSet& s) {
  Chart c{"tracking", "Hands' tracking: position error", "mm", {}, {}, {}, {}};
  const std::pair<const char*, const char*> hands[2] = {{"r", "right"}, {"l", "left"}};
  for (const auto& [h, name] : hands) {
    c.labels.push_back(std::string(name) + " plant − desired");
    c.series.push_back(s.add(distance_mm(log, std::string("meas_") + h, std::string("des_") + h)));
    c.labels.push_back(std::string(name) + " reference − desired");
    c.series.push_back(s.add(distance_mm(log, std::string("ref_") + h, std::string("des_") + h)));
    c.labels.push_back(std::string(name) + " plant − reference");
    c.series.push_back(s.add(distance_mm(log, std::string("meas_") + h, std::string("ref_") + h)));
  }
  return c;
}

// each torque as a fraction of its limit: of the T-N curve at the joint's speed (34)-(35) when the
// log has the speeds (log.joint_speeds), else of τ_max (the curve's low-speed part)
Chart torque_chart(const LogTable& log, const RunReportOptions& o, SeriesSet& s) {
  const bool scaled = !o.tau_max.empty();
  const bool tn = scaled && !o.qd_max.empty() && log.find("qd_" + o.tau_max.begin()->first) >= 0;
  Chart c{"torque", "Torques", "N·m", {}, {}, {}, {}};
  if (tn) {
    c.title = "Torques / the T-N limit at the joint's speed (limits: ±1)";
    c.unit = "τ / τ_high(q̇), τ / |τ_low(q̇)|";
    c.note = "Each torque over the limit its sign meets on the T-N curve at the plant's joint speed (log.joint_speeds).";
  } else if (scaled) {
    c.title = "Torques / τ_max (T-N limit at low speed: ±1)";
    c.unit = "τ / τ_max";
    c.note = "The T-N curve lowers the limit above a fraction (ik.torque_speed.knee) of the joint's rated speed; this "
             "log has no joint speeds (log.joint_speeds), so the lines mark the low-speed limit ±τ_max "
             "(stabilizer.saturated_cycles counts the cycles that met the curve).";
  }
  if (scaled) c.hlines = {-1, 1};
  for (const std::string& name : log.names) {
    if (name.rfind("tau_", 0) != 0) continue;
    std::vector<double> v = column(log, name);
    const std::string joint = name.substr(4);
    const auto tm = o.tau_max.find(joint);
    const double tau_max = tm == o.tau_max.end() || tm->second <= 0 ? std::nan("") : tm->second;
    if (tn) {
      const auto vm = o.qd_max.find(joint);
      const TorqueSpeedCurve curve{tau_max, vm == o.qd_max.end() ? std::nan("") : vm->second, o.tn_knee};
      const std::vector<double> qd = column(log, "qd_" + joint);
      for (std::size_t i = 0; i < v.size(); ++i) {
        // [NUMERIC] a limit of 0 (beyond q̇_max) counted as 0.1 % of τ_max: the ratio stays finite
        const double limit = v[i] >= 0 ? curve.tau_high(qd[i]) : -curve.tau_low(qd[i]);
        v[i] /= std::max(limit, 1e-3 * tau_max);
      }
    } else if (scaled) {
      for (double& x : v) x /= tau_max;
    }
    c.labels.push_back(joint);
    c.series.push_back(s.add(std::move(v)));
  }
  return c;
}

Chart qp_chart(const LogTable& log, SeriesSet& s) {
  Chart c{"qp", "QP", "", {}, {}, {}, {}};
  if (log.find("qp_solve_us") >= 0) {
    c.title = "QP solve time";
    c.unit = "µs";
    c.labels = {"solve", "cycle"};
    c.series = {s.add(column(log, "qp_solve_us")), s.add(column(log, "cycle_us"))};
  } else {
    c.title = "QP iterations (the log has no timing columns: run without --no-timing for solve times)";
    c.unit = "iterations";
    c.labels = {"iterations"};
    c.series = {s.add(column(log, "qp_iterations"))};
  }
  // relaxed (1) and held (2) cycles: the IK's outcome
  c.labels.push_back("outcome (1 relaxed, 2 held)");
  c.series.push_back(s.add(column(log, "outcome")));
  return c;
}

std::vector<Chart> charts_of(const LogTable& log, const json& summary, const RunReportOptions& o, SeriesSet& s) {
  std::vector<Chart> charts{band_chart(log, summary, o.bimanual_by_phase, "reference", s),
                            band_chart(log, summary, o.bimanual_by_phase, "plant", s),
                            tracking_chart(log, s), torque_chart(log, o, s), qp_chart(log, s)};
  if (log.find("base_tilt") >= 0) {  // the wheeled base tips over when the centre of mass leaves it
    Chart c{"base", "Plant base: tilt from the vertical", "rad", {"tilt"}, {}, {}, {}};
    c.series = {s.add(column(log, "base_tilt"))};
    charts.push_back(c);
  }
  if (log.find("obj_force") >= 0) {
    Chart c{"object", "Object force: measured against commanded", "N", {"measured", "raw"}, {}, {}, {}};
    c.series = {s.add(column(log, "obj_force")), s.add(column(log, "obj_force_raw"))};
    if (const json* f = find_figure(summary, "object.force.commanded"); f && f->is_number()) c.hlines = {f->get<double>()};
    charts.push_back(c);
  }
  if (log.find("sc_d_plant") >= 0) {
    Chart c{"self_collision", "Self-collision: smallest proxy distance", "m", {"reference", "plant"}, {}, {}, {}};
    c.series = {s.add(column(log, "sc_d_ref")), s.add(column(log, "sc_d_plant"))};
    if (const json* f = find_figure(summary, "self_collision.safety_distance"); f && f->is_number())
      c.hlines = {f->get<double>()};
    charts.push_back(c);
  }
  return charts;
}

std::vector<std::string> wanted_columns(const std::vector<std::string>& header) {
  std::vector<std::string> w{"t", "phase", "qp_solve_us", "cycle_us", "qp_iterations", "outcome", "obj_force", "obj_force_raw",
                             "sc_d_ref", "sc_d_plant", "base_tilt"};
  for (const char* p : {"err_ref", "err_plant"})
    for (const char* a : kAxes) w.push_back(std::string(p) + "_" + a);
  for (const char* p : {"des_r", "des_l", "ref_r", "ref_l", "meas_r", "meas_l"})
    for (const char* a : {"x", "y", "z"}) w.push_back(std::string(p) + "_" + a);
  for (const std::string& h : header)
    if (h.rfind("tau_", 0) == 0 || h.rfind("qd_", 0) == 0) w.push_back(h);
  return w;
}

// the charts' data as JSON: {t, series, charts, rows}
std::string chart_data(const fs::path& dir, const json& summary, const RunReportOptions& o, std::string& video_json) {
  const std::string log_path = (dir / "log.csv").string();
  const LogTable log = read_log(log_path, wanted_columns(read_log_header(log_path)));
  if (log.find("t") < 0) throw InputError(log_path, "t", "the log has no time column");
  SeriesSet s;
  const std::vector<Chart> charts = charts_of(log, summary, o, s);
  std::vector<const std::vector<double>*> ptrs;
  for (const auto& v : s.values) ptrs.push_back(&v);
  const Decimated d = decimate_min_max(column(log, "t"), ptrs, o.buckets);
  std::string out = "{\"rows\":" + std::to_string(log.rows) + ",\"shown\":" + std::to_string(d.t.size()) +
                    ",\"t\":" + html::number_array(d.t, 7) + ",\"series\":[";
  for (std::size_t k = 0; k < d.series.size(); ++k) out += (k ? "," : "") + html::number_array(d.series[k], 5);
  out += "],\"charts\":[";
  for (std::size_t i = 0; i < charts.size(); ++i) {
    const Chart& c = charts[i];
    json j{{"id", c.id}, {"title", c.title}, {"unit", c.unit}, {"labels", c.labels}, {"series", c.series},
           {"hlines", c.hlines}, {"note", c.note}};
    out += (i ? "," : "") + j.dump();
  }
  out += "],\"video\":" + video_json + "}";
  return out;
}

}  // namespace

std::string run_report_html(const fs::path& dir, const RunReportOptions& o) {
  const json summary = html::read_json(dir / "summary.json");
  if (summary.is_discarded() || !summary.is_object())
    throw InputError((dir / "summary.json").string(), "", "cannot read the run's summary");
  // the video: embedded when small, else referenced beside the page
  std::string video = "null", video_src;
  const fs::path video_file = dir / "video.mp4";
  std::error_code ec;
  if (fs::is_regular_file(video_file, ec) && fs::file_size(video_file, ec) > 0) {
    video_src = fs::file_size(video_file) <= o.embed_video_max ? "data:video/mp4;base64," + html::base64_file(video_file)
                                                               : html::relative_url(video_file, o.out);
    video = json{{"embedded", video_src.rfind("data:", 0) == 0}}.dump();
  }
  const std::string data = chart_data(dir, summary, o, video);
  const std::string name = summary.value("scenario", dir.filename().string());
  const bool pass = summary.value("pass", false);
  std::string b = "<header class=\"top\"><h1>" + html::escape(name) + "</h1><span id=\"overall\" class=\"badge " +
                  (pass ? "pass\">PASS" : "fail\">FAIL") + "</span><span class=\"facts\">mode " +
                  html::escape(summary.value("mode", "")) + " · method " + html::escape(summary.value("method", "")) +
                  " · " + html::value_text(summary.value("duration_s", json())) + " s simulated · " +
                  html::value_text(summary.value("cycles", json())) + " cycles</span></header>\n";
  if (summary.contains("failure") && !summary["failure"].is_null())
    b += "<p class=\"failure\">Run failure: " + html::escape(html::value_text(summary["failure"])) + "</p>\n";
  b += "<main class=\"layout\"><div class=\"left\">\n<section id=\"verdict\"><h2>Verdict of the expect: lines</h2>\n" +
       verdict_table(summary) + "</section>\n<section id=\"timeseries\"><h2>Time series</h2><p class=\"hint\">Drag across a chart to zoom, "
       "double-click to zoom out, hover for values, click to move the time cursor (and the video) there. "
       "<span id=\"decimation\"></span></p><div id=\"charts\"></div></section>\n"
       "<section id=\"figures\"><h2>Key figures</h2>\n" + figure_tables(summary) + "</section>\n"
       "<section id=\"scenario\"><h2>Scenario (resolved)</h2><details open><summary>scenario.yaml</summary><pre>" +
       html::escape(html::read_text(dir / "scenario.yaml")) + "</pre></details></section>\n</div>\n<aside class=\"right\">";
  if (!video_src.empty())
    b += "<video id=\"video\" controls muted playsinline preload=\"auto\" src=\"" + html::escape(video_src) + "\"></video>";
  else
    b += "<p class=\"novideo\">No video in this run (duet run --video).</p>";
  b += "<p id=\"cursor\" class=\"cursor\">t = —</p></aside></main>\n";
  return html::page(name + " — duet report", b, data);
}

}  // namespace duet::app
