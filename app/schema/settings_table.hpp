#pragma once
// The flat settings of a scenario file (name, seed, duration, model.*, control.*, ik.*,
// stabilizer.*, log.*) as one table: each row a YAML key, the Scenario member it sets (most are
// core's ik::IKSettings), the unit and scale between the two (degrees in the file, radians in the
// member), the range and one line of documentation. The table drives load_scenario's reading of
// these keys (and so `--set`, which edits the YAML before it is read), the resolved scenario's
// emitter, and the key reference of docs/scenarios.md (settings_markdown(); a test compares them).
// The other sections (trajectory, phases, object, faults, expect) have readers of their own.

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "duet/ik/bimanual_ik.hpp"
#include "yaml_reader.hpp"

namespace duet::app {

struct Scenario;

struct Setting {
  std::string key;    // dotted YAML key, e.g. "ik.damper.omega_n"
  std::string unit;   // of the value in the file
  std::string range;  // the values accepted, as the reference shows them
  std::string doc;
  // the key whose value this one takes when the file does not give it (empty: the default)
  std::string follows;
  // the key this one is an alias of (empty: none): read, never written; a file gives one of the two,
  // a `--set` of one replaces the file's other
  std::string alias_of;
  // reads the value of `key` (present in `parent`, the map at `parent_path`) into the scenario
  std::function<void(const YamlReader&, const YAML::Node& parent, const std::string& parent_path, const char* key,
                     Scenario&)>
      read;
  std::function<void(YAML::Emitter&, const Scenario&)> emit;  // the value (no key)
  std::function<void(Scenario&)> follow;                        // copies the followed key's value
};

// The rows, in the order of the file, the resolved scenario and the reference.
const std::vector<Setting>& settings_table();

// The names of ik::Mode (ik.method's, and its alias ik.mode's: task = weighted) and of
// ik::DriftMethod in a scenario file; the one parser of each.
const std::vector<std::pair<const char*, ik::Mode>>& method_names();
const std::vector<std::pair<const char*, ik::Mode>>& mode_names();
const std::vector<std::pair<const char*, ik::DriftMethod>>& drift_names();
ik::Mode read_mode(const YamlReader& r, const YAML::Node& parent, const std::string& path, const char* key);

// Checks the keys of `root` and of every map of the table below it (unknown or duplicate keys), the
// root also allowing `other_sections`, then reads every key of the table that the file gives; a key
// that it does not give keeps the scenario's default or takes the value of the key it follows.
void read_settings(const YamlReader& r, const std::vector<std::string>& other_sections, Scenario& s);
// The table's keys and values of `s` as nested maps, into a map that `out` has open.
void emit_settings(YAML::Emitter& out, const Scenario& s);
// The reference of docs/scenarios.md: | key | default | unit | range | meaning |, the defaults those
// of a default-constructed Scenario.
std::string settings_markdown();

}  // namespace duet::app
