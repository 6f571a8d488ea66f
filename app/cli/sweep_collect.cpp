// duet sweep collect: one row per run from its summary.json -> sweep.csv, sweep.json, the maps.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "duet/error.hpp"
#include "expect.hpp"
#include "paths.hpp"
#include "sweep.hpp"
#include "table_cells.hpp"

namespace duet::app {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// max over the six axes of max |error| / tolerance (Δd of (21)-(22)) at `where`, or null
json worst_over_tolerance(const json& s, const char* where) {
  const json* e = find_figure(s, std::string("relative_error.") + where + ".max_abs");
  const json* tol = find_figure(s, "tolerance");
  if (!e || !tol || !e->is_array() || !tol->is_array() || e->size() != tol->size()) return nullptr;
  double worst = 0.0;
  for (std::size_t i = 0; i < e->size(); ++i) worst = std::max(worst, (*e)[i].get<double>() / (*tol)[i].get<double>());
  return worst;
}

json row_of(const Plan& p, const PlannedRun& r) {
  const RunStatus st = run_status(p, r);
  json row{{"id", r.id}};
  for (std::size_t i = 0; i < r.labels.size(); ++i) row[p.meta["axes"][i]["name"].get<std::string>()] = r.labels[i];
  if (!row.contains("seed")) row["seed"] = r.seed;  // the resolved scenario's, unless an axis is named so
  row["state"] = state_name(st.state);
  row["exit_code"] = st.exit_code < 0 ? json(nullptr) : json(st.exit_code);
  row["out"] = r.out;
  if (st.state != RunState::Complete) return row;
  const json& s = st.summary;
  row["expect_pass"] = st.exit_code == 0;
  row["failure"] = s.contains("failure") ? s["failure"] : json(nullptr);
  row["worst_err_over_tol_reference"] = worst_over_tolerance(s, "reference");
  row["worst_err_over_tol_plant"] = worst_over_tolerance(s, "plant");
  for (const char* k : {"samples_outside_band.reference", "samples_outside_band.plant"}) {
    const json* v = find_figure(s, k);
    row[std::string("outside_band_") + (std::strchr(k, '.') + 1)] = v ? *v : json(nullptr);
  }
  for (const json& f : p.meta["figures"]) {
    const json* v = find_figure(s, f.get<std::string>());
    row[f.get<std::string>()] = v ? *v : json(nullptr);
  }
  if (s.contains("verdict")) {
    json failed = json::array();
    for (const json& v : s["verdict"])
      if (!v.value("pass", true)) failed.push_back(v.value("expect", std::string()));
    row["expect_failed"] = failed;
  }
  return row;
}

std::vector<std::string> columns(const Plan& p) {
  std::vector<std::string> c{"id"};
  for (const json& a : p.meta["axes"]) c.push_back(a["name"]);
  if (std::find(c.begin(), c.end(), "seed") == c.end()) c.push_back("seed");  // unless an axis is named so
  c.insert(c.end(), {"state", "exit_code", "expect_pass", "worst_err_over_tol_reference",
                     "worst_err_over_tol_plant", "outside_band_reference", "outside_band_plant"});
  for (const json& f : p.meta["figures"]) c.push_back(f);
  c.insert(c.end(), {"failure", "out"});
  return c;
}

std::string python() { return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3"; }

}  // namespace

int collect_sweep(const Plan& p, bool maps) {
  const std::vector<std::string> cols = columns(p);
  std::vector<json> rows;
  int missing = 0;
  for (const PlannedRun& r : p.runs) {
    rows.push_back(row_of(p, r));
    missing += rows.back()["state"] != "complete";
  }
  std::ofstream csv(p.dir / "sweep.csv");
  for (std::size_t i = 0; i < cols.size(); ++i) csv << (i ? "," : "") << cols[i];
  csv << "\n";
  for (const json& r : rows) {
    for (std::size_t i = 0; i < cols.size(); ++i)
      csv << (i ? "," : "") << csv_field(r.contains(cols[i]) ? table_cell(r[cols[i]]) : "");
    csv << "\n";
  }
  json j = p.meta;
  j["columns"] = cols;
  j["rows"] = rows;
  std::ofstream(p.dir / "sweep.json") << j.dump(2) << "\n";
  if (!csv) throw RuntimeFailure("cannot write " + (p.dir / "sweep.csv").string());
  std::fprintf(stderr, "duet sweep collect: %s, %s\n", (p.dir / "sweep.csv").c_str(), (p.dir / "sweep.json").c_str());
  if (!maps) return missing;
  const fs::path script = data_path("scripts/plot_sweep.py");
  if (!fs::exists(script)) {
    std::fprintf(stderr, "duet sweep collect: no maps: %s not found\n", script.c_str());
    return missing;
  }
  const int code = spawn_wait({python(), script.string(), (p.dir / "sweep.json").string()});
  if (code != 0) throw RuntimeFailure(script.string() + " exited " + std::to_string(code));
  return missing;
}

}  // namespace duet::app
