// The sweep file (docs/sweeps.md, "The sweep file"), the plan of its runs, the manifest.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "duet/error.hpp"
#include "expect.hpp"
#include "paths.hpp"
#include "summary_figures.hpp"
#include "sweep.hpp"
#include "yaml_reader.hpp"

namespace duet::app {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// a node as `--set` reads it back: a scalar as written, a list or a map in YAML's flow style
std::string yaml_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

std::string scalar_key(const YamlReader& r, const YAML::Node& key, const std::string& path) {
  if (!key.IsScalar() || key.Scalar().empty()) r.fail(key, path, "expected a scenario key (a dotted name)");
  return key.Scalar();
}

// `set:` and a `list:` entry: a map of scenario keys to values; an entry's `label` (when `label` is
// given) is its name in the tables and maps, not a scenario key
std::vector<SweepOverride> override_map(const YamlReader& r, const YAML::Node& m, const std::string& path,
                                        std::string* label = nullptr) {
  if (!m.IsMap() || m.size() == 0) r.fail(m, path, "expected a map of scenario keys to values (KEY: VALUE)");
  std::vector<SweepOverride> v;
  for (const auto& kv : m) {
    const std::string key = scalar_key(r, kv.first, path);
    if (label && key == "label") {
      if (!kv.second.IsScalar() || kv.second.Scalar().empty()) r.fail(kv.second, path + ".label", "expected a name");
      *label = kv.second.Scalar();
      continue;
    }
    for (const SweepOverride& o : v)
      if (o.assignment.substr(0, o.assignment.find('=')) == key)
        r.fail(kv.first, YamlReader::join(path, key), "duplicate key");
    v.push_back({key + "=" + yaml_text(kv.second), at_mark(r.file(), kv.second.Mark()), YamlReader::join(path, key)});
  }
  return v;
}

std::vector<AxisValue> key_values(const YamlReader& r, const YAML::Node& axis, const std::string& path) {
  const YAML::Node key = axis["key"], values = axis["values"];
  if (!values) r.fail(axis, path, "an axis with 'key' needs 'values' (a list)");
  const std::string k = scalar_key(r, key, path + ".key");
  if (!values.IsSequence()) r.fail(values, path + ".values", "expected a list of values");
  std::vector<AxisValue> v;
  for (std::size_t j = 0; j < values.size(); ++j) {
    const std::string text = yaml_text(values[j]);
    v.push_back({text, {{k + "=" + text, at_mark(r.file(), values[j].Mark()), path + ".values." + std::to_string(j)}}});
  }
  return v;
}

std::vector<AxisValue> list_values(const YamlReader& r, const YAML::Node& list, const std::string& path) {
  if (!list.IsSequence()) r.fail(list, path, "expected a list of maps of scenario keys to values");
  std::vector<AxisValue> v;
  for (std::size_t j = 0; j < list.size(); ++j) {
    AxisValue a;
    std::string label;
    a.overrides = override_map(r, list[j], path + "." + std::to_string(j), &label);
    if (a.overrides.empty()) r.fail(list[j], path + "." + std::to_string(j), "an entry that sets no scenario key");
    for (const SweepOverride& o : a.overrides)
      a.label += (a.label.empty() ? "" : " / ") + o.assignment.substr(o.assignment.find('=') + 1);
    if (!label.empty()) a.label = label;
    v.push_back(std::move(a));
  }
  return v;
}

// `seeds: N` (1..N) or `seeds: [s1, s2, ...]`
std::vector<AxisValue> seed_values(const YamlReader& r, const YAML::Node& axis, const std::string& path) {
  const YAML::Node seeds = axis["seeds"];
  std::vector<YAML::Node> nodes;
  std::vector<long long> values;
  auto read = [&](const YAML::Node& n, const std::string& p) {
    long long s = 0;
    try {
      s = n.as<long long>();
    } catch (const YAML::Exception&) {
      r.fail(n, p, "expected a whole number");
    }
    if (s < 0) r.fail(n, p, "a seed is a whole number >= 0");
    return s;
  };
  if (seeds.IsSequence()) {
    for (std::size_t j = 0; j < seeds.size(); ++j) {
      values.push_back(read(seeds[j], path + ".seeds." + std::to_string(j)));
      nodes.push_back(seeds[j]);
    }
  } else {
    const long long n = read(seeds, path + ".seeds");
    if (n > 100000) r.fail(seeds, path + ".seeds", "more than 100000 seeds");
    for (long long s = 1; s <= n; ++s) {
      values.push_back(s);
      nodes.push_back(seeds);
    }
  }
  std::vector<AxisValue> v;
  for (std::size_t j = 0; j < values.size(); ++j) {
    const std::string s = std::to_string(values[j]);
    v.push_back({s, {{"seed=" + s, at_mark(r.file(), nodes[j].Mark()), path + ".seeds"}}});
  }
  return v;
}

SweepAxis read_axis(const YamlReader& r, const YAML::Node& axis, const std::string& path) {
  r.check_map(axis, path, {"name", "key", "values", "list", "seeds"});
  SweepAxis a;
  a.name = r.string(axis, path, "name", "");
  if (a.name.empty() || a.name.find_first_of(" ,=\"") != std::string::npos)
    r.fail(axis["name"] ? axis["name"] : axis, path + ".name", "an axis needs a name (no blanks, commas, '=' or quotes)");
  const int kinds = (axis["key"] || axis["values"] ? 1 : 0) + (axis["list"] ? 1 : 0) + (axis["seeds"] ? 1 : 0);
  if (kinds != 1) r.fail(axis, path, "an axis has exactly one of: key with values | list | seeds");
  if (axis["list"]) a.values = list_values(r, axis["list"], path + ".list");
  else if (axis["seeds"]) a.values = seed_values(r, axis, path);
  else a.values = key_values(r, axis, path);
  if (a.values.empty()) {
    const char* k = axis["list"] ? "list" : axis["seeds"] ? "seeds" : "values";
    r.fail(axis[k], path + "." + k, "an empty axis: a sweep over it has no runs");
  }
  return a;
}

// the base scenario: relative to the sweep file's folder, else duet's data folder (as the user would
// name it: the path the plan's messages show)
fs::path scenario_path(const YamlReader& r, const YAML::Node& root) {
  const std::string given = r.string(root, "", "scenario", "");
  if (given.empty()) r.fail(root["scenario"] ? root["scenario"] : root, "scenario", "the base scenario file is required");
  fs::path p = (fs::path(r.file()).parent_path() / given).lexically_normal();
  if (fs::path(given).is_absolute() || !fs::exists(p)) p = data_path(given);
  if (!fs::is_regular_file(p)) r.fail(root["scenario"], "scenario", "no such scenario file: " + given);
  return p;
}

void read_collect(const YamlReader& r, const YAML::Node& root, SweepFile& s) {
  if (const YAML::Node f = root["figures"]) {
    if (!f.IsSequence()) r.fail(f, "figures", "expected a list of summary figures");
    const std::vector<std::string>& known = summary_metrics();
    for (std::size_t j = 0; j < f.size(); ++j) {
      const std::string p = "figures." + std::to_string(j);
      if (!f[j].IsScalar()) r.fail(f[j], p, "expected a summary figure's name");
      if (std::find(known.begin(), known.end(), f[j].Scalar()) == known.end())
        r.fail(f[j], p, "'" + f[j].Scalar() + "' is not a figure of summary.json (docs/scenarios.md, expect: lines)");
      s.figures.push_back(f[j].Scalar());
    }
  }
  if (const YAML::Node m = root["map"]) {
    r.check_map(m, "map", {"x", "y"});
    s.map_x = r.string(m, "map", "x", "");
    s.map_y = r.string(m, "map", "y", "");
    for (const char* k : {"x", "y"}) {
      const std::string& name = k[0] == 'x' ? s.map_x : s.map_y;
      const bool known = std::any_of(s.axes.begin(), s.axes.end(), [&](const SweepAxis& a) { return a.name == name; });
      if (!known) r.fail(m[k] ? m[k] : m, std::string("map.") + k, "'" + name + "' is not the name of an axis");
    }
    if (s.map_x == s.map_y) r.fail(m["y"], "map.y", "the map's x and y are the same axis");
  }
}

}  // namespace

SweepFile read_sweep(const std::string& path) {
  const YamlReader r = YamlReader::from_file(path);
  const YAML::Node& root = r.root();
  r.check_map(root, "", {"name", "description", "scenario", "set", "axes", "figures", "map", "timing"});
  SweepFile s;
  s.file = path;
  s.name = r.string(root, "", "name", fs::path(path).stem().string());
  s.description = r.string(root, "", "description", "");
  s.scenario_shown = scenario_path(r, root).string();
  s.scenario = fs::absolute(s.scenario_shown).lexically_normal().string();
  s.scenario_where = at_mark(path, root["scenario"].Mark());
  if (root["set"]) s.set = override_map(r, root["set"], "set");
  const YAML::Node axes = root["axes"];
  if (!axes || !axes.IsSequence() || axes.size() == 0)
    r.fail(axes ? axes : root, "axes", "a sweep needs a list of axes, at least one");
  std::set<std::string> names;
  for (std::size_t i = 0; i < axes.size(); ++i) {
    s.axes.push_back(read_axis(r, axes[i], "axes." + std::to_string(i)));
    if (!names.insert(s.axes.back().name).second)
      r.fail(axes[i]["name"], "axes." + std::to_string(i) + ".name", "another axis has this name");
  }
  s.timing = r.boolean(root, "", "timing", false);
  read_collect(r, root, s);
  return s;
}

namespace {

std::string key_of(const std::string& assignment) { return assignment.substr(0, assignment.find('=')); }

// the scenario's error, at the sweep file's line of the override it is about
[[noreturn]] void rethrow_at_override(const InputError& e, const std::vector<const SweepOverride*>& given,
                                      const SweepFile& sweep, int id) {
  for (const SweepOverride* o : given)
    if (e.where() == "--set " + o->assignment) throw InputError(o->where, o->path, e.what());
  // the scenario names a key of the override's, or the override's parent (the map it added to)
  for (const bool parent : {false, true}) {
    for (const SweepOverride* o : given) {
      std::string k = key_of(o->assignment);
      if (parent) k = k.substr(0, k.rfind('.') == std::string::npos ? 0 : k.rfind('.') + 1);
      if (!e.key().empty() && !k.empty() && (e.key().rfind(k, 0) == 0 || k.rfind(e.key(), 0) == 0))
        throw InputError(o->where, o->path, e.what());
    }
  }
  std::string sets;
  for (const SweepOverride* o : given) sets += " --set " + o->assignment;
  throw InputError(sweep.scenario_where, "scenario", "run " + std::to_string(id) + " (" + sets.substr(1) + "): " + e.what());
}

}  // namespace

std::vector<PlannedRun> plan_sweep(const SweepFile& sweep) {
  std::size_t total = 1;
  for (const SweepAxis& a : sweep.axes) {
    total *= a.values.size();
    if (total > 1000000) throw InputError(sweep.file, "axes", "more than a million runs");
  }
  std::vector<PlannedRun> runs;
  std::vector<std::size_t> index(sweep.axes.size(), 0);
  for (std::size_t id = 0; id < total; ++id) {
    std::size_t rest = id;  // the first axis slowest
    for (std::size_t i = sweep.axes.size(); i-- > 0;) {
      index[i] = rest % sweep.axes[i].values.size();
      rest /= sweep.axes[i].values.size();
    }
    std::vector<const SweepOverride*> given;
    for (const SweepOverride& o : sweep.set) given.push_back(&o);
    PlannedRun run;
    for (std::size_t i = 0; i < sweep.axes.size(); ++i) {
      const AxisValue& v = sweep.axes[i].values[index[i]];
      run.labels.push_back(v.label);
      for (const SweepOverride& o : v.overrides) {
        for (const SweepOverride* g : given)
          if (key_of(g->assignment) == key_of(o.assignment))
            throw InputError(o.where, o.path, "'" + key_of(o.assignment) + "' is also set at " + g->where);
        given.push_back(&o);
      }
    }
    for (const SweepOverride* o : given) run.overrides.push_back(o->assignment);
    try {
      run.seed = load_scenario(sweep.scenario_shown, run.overrides).seed;
    } catch (const InputError& e) {
      rethrow_at_override(e, given, sweep, static_cast<int>(id));
    }
    run.id = static_cast<int>(id);
    run.scenario = sweep.scenario;
    char folder[32];
    std::snprintf(folder, sizeof folder, "runs/%04zu", id);
    run.out = folder;
    runs.push_back(std::move(run));
  }
  return runs;
}

void write_plan(const fs::path& dir, const SweepFile& sweep, const std::vector<PlannedRun>& runs) {
  std::ostringstream lines, ids;
  for (const PlannedRun& r : runs) {
    json axes = json::object();
    for (std::size_t i = 0; i < sweep.axes.size(); ++i) axes[sweep.axes[i].name] = r.labels[i];
    lines << json{{"id", r.id}, {"scenario", r.scenario}, {"overrides", r.overrides}, {"axes", axes},
                  {"seed", r.seed}, {"out", r.out}}.dump() << "\n";
    ids << r.id << "\n";
  }
  const fs::path manifest = dir / "runs.jsonl";
  if (fs::exists(manifest) && read_text(manifest) != lines.str())
    throw InputError(dir.string(), "", "holds the plan of another sweep (runs.jsonl differs): choose another --out");
  json axes = json::array();
  for (const SweepAxis& a : sweep.axes) {
    json labels = json::array();
    for (const AxisValue& v : a.values) labels.push_back(v.label);
    axes.push_back({{"name", a.name}, {"labels", labels}});
  }
  const json meta{{"sweep", fs::absolute(sweep.file).lexically_normal().string()}, {"name", sweep.name},
                  {"description", sweep.description}, {"scenario", sweep.scenario}, {"axes", axes},
                  {"figures", sweep.figures}, {"map", {{"x", sweep.map_x}, {"y", sweep.map_y}}},
                  {"timing", sweep.timing}, {"runs", runs.size()}};
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw RuntimeFailure("cannot create " + dir.string() + ": " + ec.message());
  std::ofstream(manifest) << lines.str();
  std::ofstream(dir / "ids.txt") << ids.str();
  std::ofstream plan(dir / "plan.json");
  plan << meta.dump(2) << "\n";
  if (!plan) throw RuntimeFailure("cannot write " + (dir / "plan.json").string());
}

Plan read_plan(const fs::path& dir) {
  Plan p;
  p.dir = fs::absolute(dir).lexically_normal();
  const fs::path manifest = p.dir / "runs.jsonl", meta = p.dir / "plan.json";
  if (!fs::exists(manifest) || !fs::exists(meta))
    throw InputError(dir.string(), "", "holds no sweep plan (runs.jsonl, plan.json): run `duet sweep plan` first");
  p.meta = json::parse(read_text(meta), nullptr, false);
  if (p.meta.is_discarded()) throw InputError(meta.string(), "", "not JSON");
  std::istringstream in(read_text(manifest));
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    const json j = json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.contains("id") || j["id"] != static_cast<int>(p.runs.size()))
      throw InputError(manifest.string() + ":" + std::to_string(line_no), "", "not a manifest line of run " +
                                                                              std::to_string(p.runs.size()));
    PlannedRun r;
    r.id = j["id"];
    r.scenario = j["scenario"];
    r.overrides = j["overrides"].get<std::vector<std::string>>();
    for (const json& a : p.meta["axes"]) r.labels.push_back(j["axes"][a["name"].get<std::string>()]);
    r.seed = j["seed"];
    r.out = j["out"];
    p.runs.push_back(std::move(r));
  }
  return p;
}

RunStatus run_status(const Plan& plan, const PlannedRun& run) {
  RunStatus s;
  const fs::path folder = plan.dir / run.out;
  if (!fs::exists(folder / "summary.json")) {
    s.state = fs::exists(folder / "log.csv") ? RunState::Incomplete : RunState::NotRun;
    return s;
  }
  std::ifstream in(folder / "summary.json");
  s.summary = json::parse(in, nullptr, false);
  if (s.summary.is_discarded() || !s.summary.contains("exit_code")) {
    s.state = RunState::Incomplete;
    s.summary = nullptr;
    return s;
  }
  s.exit_code = s.summary["exit_code"];
  const json& i = s.summary.contains("interrupted") ? s.summary["interrupted"] : json(false);
  const bool interrupted = (i.is_boolean() && i.get<bool>()) || (i.is_number() && i.get<double>() != 0) ||
                           s.exit_code == 130 || s.exit_code == 143;
  s.state = interrupted ? RunState::Interrupted : RunState::Complete;
  return s;
}

const char* state_name(RunState s) {
  switch (s) {
    case RunState::NotRun: return "not run";
    case RunState::Incomplete: return "incomplete";
    case RunState::Interrupted: return "interrupted";
    case RunState::Complete: return "complete";
  }
  return "?";
}

std::string id_ranges(const std::vector<int>& ids) {
  std::string s;
  for (std::size_t i = 0; i < ids.size();) {
    std::size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1) ++j;
    if (!s.empty()) s += ',';
    s += std::to_string(ids[i]);
    if (j > i) s += "-" + std::to_string(ids[j]);
    i = j + 1;
  }
  return s;
}

}  // namespace duet::app
