// report.html of a comparison, a sweep, and the index of a results folder (html_report.hpp).

#include <algorithm>
#include <fstream>

#include "duet/error.hpp"
#include "html_page.hpp"
#include "html_report.hpp"

namespace duet::app {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

const char* const kAxes[6] = {"x", "y", "z", "rx", "ry", "rz"};

// the rows of a sweep: sweep.json's "runs" (or the file itself when it is a list)
json sweep_rows(const fs::path& dir) {
  const json s = html::read_json(dir / "sweep.json");
  if (s.is_discarded()) throw InputError((dir / "sweep.json").string(), "", "cannot read the sweep's table");
  const json rows = s.is_array() ? s : s.contains("rows") ? s["rows"] : s.value("runs", json::array());
  if (!rows.is_array()) throw InputError((dir / "sweep.json").string(), "runs", "not a list of rows");
  return rows;
}

// the output folder a manifest / sweep row names
std::string folder_field(const json& row) {
  for (const char* k : {"dir", "out", "out_dir", "output", "folder", "run_dir"})
    if (row.contains(k) && row[k].is_string()) return row[k].get<std::string>();
  return {};
}

fs::path sweep_run_dir(const fs::path& dir, const json& row, const std::vector<json>& manifest) {
  std::string f = folder_field(row);
  if (f.empty() && row.contains("id"))
    for (const json& m : manifest)
      if (m.value("id", json()) == row["id"]) f = folder_field(m);
  if (f.empty()) return {};
  const fs::path p(f);
  if (p.is_absolute() || fs::exists(p)) return p;
  return dir / p;
}

std::vector<json> read_manifest(const fs::path& dir) {
  std::vector<json> lines;
  std::ifstream in(dir / "runs.jsonl");
  for (std::string line; std::getline(in, line);) {
    json j = json::parse(line, nullptr, false);
    if (!j.is_discarded()) lines.push_back(std::move(j));
  }
  return lines;
}

std::string cell_class(const std::string& column, const json& v) {
  if (v.is_boolean()) return v.get<bool>() ? " class=\"pass\"" : " class=\"fail\"";
  if (column.find("over_tol") != std::string::npos && v.is_number())
    return v.get<double>() < 1.0 ? " class=\"inside\"" : " class=\"outside\"";
  return "";
}

// a table of rows with the given columns, each row linking to its run's report
std::string row_table(const std::vector<std::string>& columns, const json& rows, const std::vector<fs::path>& runs,
                      const fs::path& out) {
  std::string t = "<table class=\"runs\"><thead><tr><th>report</th>";
  for (const std::string& c : columns) t += "<th>" + html::escape(c) + "</th>";
  t += "</tr></thead><tbody>\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const bool linked = i < runs.size() && !runs[i].empty();
    t += "<tr class=\"run-row\">";
    t += linked ? "<td><a class=\"run-link\" href=\"" + html::escape(html::relative_url(runs[i] / "report.html", out)) +
                      "\">report</a></td>"
                : "<td>—</td>";
    for (const std::string& c : columns) {
      const json v = rows[i].value(c, json());
      t += "<td" + cell_class(c, v) + ">" + html::escape(html::value_text(v)) + "</td>";
    }
    t += "</tr>\n";
  }
  return t + "</tbody></table>\n";
}

// the worst max |error| / tolerance over the six axes of a comparison row
double worst_over_tol(const json& row, const std::string& where) {
  double w = -1.0;
  for (const char* a : kAxes) {
    const json v = row.value("max_err_over_tol_" + where + "_" + std::string(a), json());
    if (v.is_number()) w = std::max(w, v.get<double>());
  }
  return w;
}

// scenario × method, the worst max |error| / tolerance in each cell (green inside the band, red outside)
std::string comparison_map(const json& rows, const std::vector<fs::path>& runs, const fs::path& out,
                           const std::string& where) {
  std::vector<std::string> scenarios, methods;
  for (const json& r : rows) {
    const std::string s = r.value("scenario", ""), m = r.value("method", "");
    if (std::find(scenarios.begin(), scenarios.end(), s) == scenarios.end()) scenarios.push_back(s);
    if (std::find(methods.begin(), methods.end(), m) == methods.end()) methods.push_back(m);
  }
  std::string t = "<table class=\"map\"><caption>worst max |error| / tolerance over the six axes at the " + where +
                  " (below 1: inside the band)</caption><thead><tr><th></th>";
  for (const std::string& m : methods) t += "<th>" + html::escape(m) + "</th>";
  t += "</tr></thead><tbody>\n";
  for (const std::string& s : scenarios) {
    t += "<tr><th>" + html::escape(s) + "</th>";
    for (const std::string& m : methods) {
      std::string c = "<td>—</td>";
      for (std::size_t i = 0; i < rows.size(); ++i) {
        if (rows[i].value("scenario", "") != s || rows[i].value("method", "") != m) continue;
        const double w = worst_over_tol(rows[i], where);
        const std::string href = html::escape(html::relative_url(runs[i] / "report.html", out));
        c = std::string("<td class=\"") + (w < 0 ? "" : w < 1.0 ? "inside" : "outside") + "\"><a href=\"" + href +
            "\">" + (w < 0 ? "—" : html::number(w, 3)) + "</a></td>";
      }
      t += c;
    }
    t += "</tr>\n";
  }
  return t + "</tbody></table>\n";
}

// the labels of a sweep axis, in sweep.json's order (its "axes"), else in the rows' order
std::vector<std::string> axis_labels(const json& sweep, const json& rows, const std::string& axis) {
  std::vector<std::string> labels;
  for (const json& a : sweep.value("axes", json::array()))
    if (a.is_object() && a.value("name", "") == axis)
      for (const json& l : a.value("labels", json::array())) labels.push_back(html::value_text(l));
  for (const json& r : rows) {
    const std::string l = html::value_text(r.value(axis, json()));
    if (std::find(labels.begin(), labels.end(), l) == labels.end()) labels.push_back(l);
  }
  return labels;
}

// sweep.json's "map" {x, y}: y × x, in each cell the worst `figure` over the rows there (other axes,
// e.g. seeds), linking to that row's run (green below 1: inside the band, red above)
std::string sweep_map(const json& sweep, const json& rows, const std::vector<fs::path>& runs, const fs::path& out,
                      const std::string& figure) {
  const json map = sweep.is_object() ? sweep.value("map", json()) : json();
  if (!map.is_object() || !map.contains("x") || !map.contains("y")) return {};
  const std::string x = map["x"].get<std::string>(), y = map["y"].get<std::string>();
  const std::vector<std::string> xs = axis_labels(sweep, rows, x), ys = axis_labels(sweep, rows, y);
  std::string t = "<table class=\"map\"><caption>" + html::escape(figure) + ": the worst over the runs of each cell (" +
                  html::escape(y) + " × " + html::escape(x) + "; below 1: inside the band)</caption><thead><tr><th>" +
                  html::escape(y) + " \\ " + html::escape(x) + "</th>";
  for (const std::string& l : xs) t += "<th>" + html::escape(l) + "</th>";
  t += "</tr></thead><tbody>\n";
  for (const std::string& ly : ys) {
    t += "<tr><th>" + html::escape(ly) + "</th>";
    for (const std::string& lx : xs) {
      double worst = -1.0;
      std::size_t at = rows.size();
      for (std::size_t i = 0; i < rows.size(); ++i) {
        const json v = rows[i].value(figure, json());
        if (html::value_text(rows[i].value(x, json())) != lx || html::value_text(rows[i].value(y, json())) != ly ||
            !v.is_number() || v.get<double>() <= worst)
          continue;
        worst = v.get<double>();
        at = i;
      }
      if (at == rows.size()) {
        t += "<td>—</td>";
        continue;
      }
      const std::string text = html::number(worst, 3);
      t += std::string("<td class=\"") + (worst < 1.0 ? "inside" : "outside") + "\">" +
           (at < runs.size() && !runs[at].empty()
                ? "<a href=\"" + html::escape(html::relative_url(runs[at] / "report.html", out)) + "\">" + text + "</a>"
                : text) +
           "</td>";
    }
    t += "</tr>\n";
  }
  return t + "</tbody></table>\n";
}

// the folder's own name, also for "results/" or "."
std::string folder_name(const fs::path& dir) { return fs::weakly_canonical(fs::absolute(dir)).filename().string(); }

const char* kind_name(ReportKind k) {
  switch (k) {
    case ReportKind::run: return "run";
    case ReportKind::comparison: return "comparison";
    case ReportKind::sweep: return "sweep";
    case ReportKind::index: return "index";
  }
  return "";
}

}  // namespace

ReportKind report_kind(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir.string(), "", "not a folder");
  if (fs::exists(dir / "summary.json")) return ReportKind::run;
  if (fs::exists(dir / "comparison.json")) return ReportKind::comparison;
  if (fs::exists(dir / "sweep.json")) return ReportKind::sweep;
  return ReportKind::index;
}

std::vector<fs::path> collection_runs(const fs::path& dir, ReportKind kind) {
  std::vector<fs::path> runs;
  if (kind == ReportKind::comparison) {
    const json c = html::read_json(dir / "comparison.json");
    if (c.is_discarded()) throw InputError((dir / "comparison.json").string(), "", "cannot read the comparison");
    for (const json& r : c.value("runs", json::array()))
      runs.push_back(dir / "runs" / r.value("scenario", "") / r.value("method", ""));
  } else if (kind == ReportKind::sweep) {
    const std::vector<json> manifest = read_manifest(dir);
    for (const json& r : sweep_rows(dir)) runs.push_back(sweep_run_dir(dir, r, manifest));
  }
  return runs;
}

std::string comparison_report_html(const fs::path& dir, const fs::path& out) {
  const json c = html::read_json(dir / "comparison.json");
  if (c.is_discarded()) throw InputError((dir / "comparison.json").string(), "", "cannot read the comparison");
  const json rows = c.value("runs", json::array());
  const std::vector<std::string> columns = c.value("columns", std::vector<std::string>{});
  const std::vector<fs::path> runs = collection_runs(dir, ReportKind::comparison);
  std::string b = "<header class=\"top\"><h1>Comparison: " + html::escape(folder_name(dir)) +
                  "</h1><span class=\"facts\">" + std::to_string(rows.size()) + " runs</span></header>\n<main>\n"
                  "<section id=\"maps\"><h2>Maps</h2>\n" +
                  comparison_map(rows, runs, out, "reference") + comparison_map(rows, runs, out, "plant") +
                  html::png_figures(dir) + "</section>\n<section id=\"table\"><h2>Runs</h2>\n" +
                  row_table(columns, rows, runs, out) + "</section>\n</main>\n";
  return html::page("Comparison — duet report", b, "{\"kind\":\"comparison\"}");
}

std::string sweep_report_html(const fs::path& dir, const fs::path& out) {
  const json s = html::read_json(dir / "sweep.json");
  const json rows = sweep_rows(dir);
  std::vector<std::string> columns;
  if (s.is_object() && s.contains("columns") && s["columns"].is_array()) {
    for (const json& c : s["columns"])
      if (c.is_string()) columns.push_back(c.get<std::string>());
  } else {
    for (const json& r : rows)
      for (const auto& [k, v] : r.items())
        if (!v.is_structured() && std::find(columns.begin(), columns.end(), k) == columns.end()) columns.push_back(k);
  }
  const std::vector<fs::path> runs = collection_runs(dir, ReportKind::sweep);
  std::string b = "<header class=\"top\"><h1>Sweep: " + html::escape(folder_name(dir)) +
                  "</h1><span class=\"facts\">" + std::to_string(rows.size()) + " runs</span></header>\n<main>\n"
                  "<section id=\"maps\"><h2>Maps</h2>\n" + sweep_map(s, rows, runs, out, "worst_err_over_tol_reference") +
                  sweep_map(s, rows, runs, out, "worst_err_over_tol_plant") + html::png_figures(dir) +
                  "</section>\n<section id=\"table\"><h2>Runs</h2>\n" + row_table(columns, rows, runs, out) +
                  "</section>\n</main>\n";
  return html::page("Sweep — duet report", b, "{\"kind\":\"sweep\"}");
}

std::string index_html(const fs::path& dir, const std::vector<IndexEntry>& entries, const fs::path& out) {
  std::string t = "<table class=\"runs\"><thead><tr><th>report</th><th>kind</th><th>verdict</th><th>scenario</th>"
                  "</tr></thead><tbody>\n";
  for (const IndexEntry& e : entries) {
    std::string verdict = "—", scenario;
    if (e.kind == ReportKind::run) {
      const json s = html::read_json(e.dir / "summary.json");
      if (!s.is_discarded() && s.is_object()) {
        verdict = s.value("pass", false) ? "pass" : "FAIL";
        scenario = s.value("scenario", "");
      }
    }
    t += "<tr class=\"run-row\"><td><a class=\"run-link\" href=\"" + html::escape(html::relative_url(e.report, out)) +
         "\">" + html::escape(e.dir.lexically_relative(dir).generic_string()) + "</a></td><td>" + kind_name(e.kind) +
         "</td><td class=\"" + (verdict == "pass" ? "pass" : verdict == "FAIL" ? "fail" : "") + "\">" + verdict +
         "</td><td>" + html::escape(scenario) + "</td></tr>\n";
  }
  t += "</tbody></table>\n";
  const std::string b = "<header class=\"top\"><h1>Results: " + html::escape(folder_name(dir)) +
                        "</h1><span class=\"facts\">" + std::to_string(entries.size()) +
                        " reports</span></header>\n<main><section id=\"table\">" + t + "</section>\n" +
                        "<section id=\"maps\">" + html::png_figures(dir) + "</section></main>\n";
  return html::page("Results — duet report", b, "{\"kind\":\"index\"}");
}

}  // namespace duet::app
