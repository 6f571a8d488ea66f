// libFuzzer target: the scenario reader (app/schema/scenario.cpp over app/schema/yaml_reader.cpp) and its --set
// overrides. An input is a scenario file; its lines that start with "#set " (YAML comments, so
// invisible to the parser) are also applied as `--set` overrides. The only exception allowed out of
// load_scenario is InputError; a scenario that loads must write a resolved YAML that loads again to
// the same resolved YAML (what a run folder's scenario.yaml promises). docs/reliability.md.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "duet/error.hpp"
#include "expect.hpp"
#include "scenario.hpp"

namespace {

namespace fs = std::filesystem;

// one scratch folder per process; the file name is fixed, so that the scenario's default name is too
const fs::path& scratch() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("duet_fuzz_scenario_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

// `context` (a resolved scenario) is printed first and the one-line verdict last, so that the tail
// of the log that scripts/test shows always holds the verdict
[[noreturn]] void broken(const char* what, const std::string& detail, const std::string& context = "") {
  if (!context.empty()) std::fprintf(stderr, "%s\n", context.c_str());
  std::fprintf(stderr, "fuzz_scenario: %s: %s\n", what, detail.c_str());
  std::abort();
}

duet::app::Scenario load(const fs::path& file, const std::vector<std::string>& sets) {
  try {
    return duet::app::load_scenario(file.string(), sets);
  } catch (const duet::InputError&) {
    throw;
  } catch (const std::exception& e) {
    broken("an exception other than InputError", e.what());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> sets;
  for (std::size_t p = 0; p < text.size();) {
    std::size_t end = text.find('\n', p);
    if (end == std::string::npos) end = text.size();
    if (text.compare(p, 5, "#set ") == 0) sets.push_back(text.substr(p + 5, end - p - 5));
    p = end + 1;
  }
  const fs::path file = scratch() / "fuzz.yaml";
  std::ofstream(file, std::ios::binary) << text;

  duet::app::Scenario s;
  try {
    s = load(file, sets);
  } catch (const duet::InputError&) {
    return 0;  // refused with a message: the expected outcome for most inputs
  }
  // accepted: the resolved scenario reads back to itself
  const std::string resolved = s.resolved_yaml();
  const fs::path again = scratch() / "resolved.yaml";
  std::ofstream(again, std::ios::binary) << resolved;
  try {
    const duet::app::Scenario b = load(again, {});
    if (b.resolved_yaml() != resolved) {
      broken("the resolved scenario reads back differently", "the second resolution is above the first",
             b.resolved_yaml() + "\n----\n" + resolved);
    }
  } catch (const duet::InputError& e) {
    broken("the resolved scenario is refused", e.what(), resolved);
  }
  return 0;
}
