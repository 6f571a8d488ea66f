// The bad-input corpus (tests/data/bad_inputs/, its README.md): every case of cases.txt runs the
// `duet` command on a bad file (a scenario, a scenario with --set overrides, a URDF, an MJCF, a home
// pose, a trajectory CSV, a QP file) and must exit 2 with one "duet: error: " line holding the
// expected message (file:line:column or the key, and what was expected), print nothing on stdout,
// write no results folder, and leave no sanitizer report.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "duet/error.hpp"
#include "expect.hpp"
#include "scenario.hpp"

namespace duet::app {
namespace {

namespace fs = std::filesystem;

const fs::path kCorpus = fs::path(DUET_TEST_DATA_DIR) / "bad_inputs";

struct Case {
  int line = 0;                   // of cases.txt
  std::string kind;               // scenario, set, urdf, mjcf, home, csv, qp, compare, sweep
  std::vector<std::string> args;  // of `duet`, paths relative to the corpus folder
  std::string fragment;           // the message must contain it
  std::string text;               // the command as written
  std::string gap;                // "!! results-folder: why": a known gap, reported, not failed
};

// Words separated by blanks; '...' quotes a word that holds blanks (no escapes).
std::vector<std::string> split_words(const std::string& s, int line) {
  std::vector<std::string> words;
  std::size_t i = 0;
  while (i < s.size()) {
    if (s[i] == ' ' || s[i] == '\t') {
      ++i;
      continue;
    }
    std::string w;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') {
      if (s[i] == '\'') {
        const std::size_t end = s.find('\'', i + 1);
        if (end == std::string::npos) throw std::runtime_error("cases.txt:" + std::to_string(line) + ": unclosed quote");
        w += s.substr(i + 1, end - i - 1);
        i = end + 1;
      } else {
        w += s[i++];
      }
    }
    words.push_back(w);
  }
  return words;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// cases.txt: "KIND: duet-arguments" on one line, "  => expected fragment" on the next, and
// optionally "  !! results-folder: why" (a known gap: the command writes its folder first).
std::vector<Case> read_cases() {
  std::ifstream in(kCorpus / "cases.txt");
  if (!in) throw std::runtime_error("cannot open " + (kCorpus / "cases.txt").string());
  std::vector<Case> cases;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::string where = "cases.txt:" + std::to_string(number);
    if (t.rfind("=>", 0) == 0) {
      if (cases.empty() || !cases.back().fragment.empty()) throw std::runtime_error(where + ": '=>' without a case");
      cases.back().fragment = trim(t.substr(2));
      if (cases.back().fragment.empty()) throw std::runtime_error(where + ": empty fragment");
      continue;
    }
    if (t.rfind("!!", 0) == 0) {
      if (cases.empty() || cases.back().fragment.empty()) throw std::runtime_error(where + ": '!!' without a case");
      cases.back().gap = trim(t.substr(2));
      if (cases.back().gap.rfind("results-folder:", 0) != 0)
        throw std::runtime_error(where + ": the only known gap is 'results-folder: why'");
      continue;
    }
    if (!cases.empty() && cases.back().fragment.empty()) throw std::runtime_error(where + ": the case above has no '=>'");
    const std::size_t colon = t.find(':');
    if (colon == std::string::npos) throw std::runtime_error(where + ": expected 'KIND: ARGS'");
    Case c;
    c.line = number;
    c.kind = t.substr(0, colon);
    c.text = trim(t.substr(colon + 1));
    c.args = split_words(c.text, number);
    if (c.args.empty()) throw std::runtime_error(where + ": no command");
    cases.push_back(std::move(c));
  }
  if (!cases.empty() && cases.back().fragment.empty()) throw std::runtime_error("cases.txt: the last case has no '=>'");
  return cases;
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Outcome {
  int exit_code = -1;  // -1: killed by a signal
  std::string out, err;
};

// Runs `duet ARGS` in the corpus folder (so that the cases' relative paths resolve there).
Outcome run_duet(const std::vector<std::string>& args, const fs::path& scratch) {
  std::string cmd = "cd " + quote(kCorpus.string()) + " && " + quote(DUET_BINARY);
  for (const std::string& a : args) cmd.append(" ").append(quote(a));  // (not " " + …: GCC 12's -Wrestrict)
  cmd += " >" + quote((scratch / "stdout").string()) + " 2>" + quote((scratch / "stderr").string());
  const int status = std::system(cmd.c_str());
  Outcome o;
  if (WIFEXITED(status)) o.exit_code = WEXITSTATUS(status);
  o.out = slurp(scratch / "stdout");
  o.err = slurp(scratch / "stderr");
  return o;
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
  return n;
}

class BadInputCorpus : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = fs::temp_directory_path() / ("duet_bad_inputs_" + std::to_string(::getpid()));
    fs::remove_all(scratch_);
    fs::create_directories(scratch_);
  }
  void TearDown() override { fs::remove_all(scratch_); }
  fs::path scratch_;
};

TEST_F(BadInputCorpus, TheBaseScenarioIsValid) {
  // the cases that give their bad input through --set start from base.yaml: it must be good
  const Outcome o = run_duet({"validate", "base.yaml"}, scratch_);
  EXPECT_EQ(o.exit_code, 0) << o.err;
}

TEST_F(BadInputCorpus, EveryCaseExitsTwoWithItsMessageAndWritesNothing) {
  const std::vector<Case> cases = read_cases();
  ASSERT_GE(cases.size(), 60u);
  const fs::path results = scratch_ / "results";
  std::map<std::string, int> tried;
  std::vector<std::string> gaps;
  for (const Case& c : cases) {
    std::vector<std::string> args = c.args;
    if (args[0] == "run" || args[0] == "render") {
      args.insert(args.end(), {"--quiet", "--out", results.string()});
    } else if (args[0] == "compare" || (args[0] == "sweep" && args.size() > 1 && args[1] == "plan")) {
      args.insert(args.end(), {"--out", results.string()});
    }
    const Outcome o = run_duet(args, scratch_);
    ++tried[c.kind];
    const std::string label = "cases.txt:" + std::to_string(c.line) + " (" + c.kind + ": " + c.text + ")";
    const std::string shown = "\n  stderr:   " + o.err + "  expected: " + c.fragment;
    EXPECT_EQ(o.exit_code, 2) << label << shown;
    EXPECT_NE(o.err.find(c.fragment), std::string::npos) << label << shown;
    EXPECT_EQ(count(o.err, "duet: error: "), 1) << label << ": one error message" << shown;
    EXPECT_EQ(o.err.find("Sanitizer"), std::string::npos) << label << shown;
    EXPECT_EQ(o.err.find("runtime error:"), std::string::npos) << label << shown;
    EXPECT_TRUE(o.out.empty()) << label << ": printed on stdout: " << o.out;
    if (c.gap.empty()) EXPECT_FALSE(fs::exists(results)) << label << ": left a results folder";
    else if (fs::exists(results)) gaps.push_back("cases.txt:" + std::to_string(c.line) + ": " + c.gap);
    else ADD_FAILURE() << label << ": marked as a known gap, but it holds now: remove the '!!' line";
    fs::remove_all(results);
  }
  std::string by_kind;
  int total = 0;
  for (const auto& [kind, n] : tried) {
    by_kind += (by_kind.empty() ? "" : ", ") + kind + " " + std::to_string(n);
    total += n;
  }
  std::printf("bad-input corpus: %d cases tried (%s)\n", total, by_kind.c_str());
  if (!gaps.empty()) {
    std::printf("bad-input corpus: %zu known gaps (a results folder is written before the error):\n", gaps.size());
    for (const std::string& g : gaps) std::printf("  %s\n", g.c_str());
  }
  ::testing::Test::RecordProperty("cases_tried", total);
}

TEST(BadInputCorpusFiles, EveryFileOfTheCorpusIsUsedByACase) {
  // a bad file that no case names would be silently untested
  std::string all;
  for (const Case& c : read_cases())
    for (const std::string& a : c.args) all += a + "\n";
  for (const auto& e : fs::recursive_directory_iterator(kCorpus)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), kCorpus).string();
    if (rel == "cases.txt" || rel == "README.md" || rel == "base.yaml") continue;
    EXPECT_NE(all.find(rel), std::string::npos) << rel << " is not used by any case of cases.txt";
  }
}

class Overrides : public ::testing::Test {
 protected:
  fs::path file_ = fs::path(DUET_SOURCE_DIR) / "scenarios" / "e1_tracking_constrained.yaml";
  std::string error_of(const std::vector<std::string>& sets) {
    try {
      load_scenario(file_.string(), sets);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(Overrides, ValuesAreReadAsYamlAndReplaceTheFile) {
  const Scenario s = load_scenario(file_.string(), {"ik.tolerance.position=[0.01, 0.02, 0.005]", "ik.mode=task",
                                                    "trajectory.frequency=0.05", "duration=7",
                                                    "ik.tolerance.orientation_deg=1"});
  EXPECT_DOUBLE_EQ(s.ik.delta_d[1], 0.02);
  EXPECT_DOUBLE_EQ(s.ik.delta_d[3], M_PI / 180.0);
  EXPECT_EQ(s.ik.mode, ik::Mode::Task);
  EXPECT_DOUBLE_EQ(s.trajectory.frequency, 0.05);
  EXPECT_DOUBLE_EQ(s.duration, 7.0);
  EXPECT_DOUBLE_EQ(s.phases.back().duration, 4.0);  // 3 s approach, the rest tracking
}

TEST_F(Overrides, BadOverridesNameTheOverride) {
  EXPECT_NE(error_of({"ik.mode=fast"}).find("--set ik.mode=fast: key 'ik.mode': 'fast' is not one of"), std::string::npos);
  EXPECT_NE(error_of({"ik.tolerance.position=-1"}).find("--set ik.tolerance.position=-1: key 'ik.tolerance.position'"),
            std::string::npos);
  EXPECT_NE(error_of({"ik.tolerence=1"}).find("key 'ik.tolerence': unknown key"), std::string::npos);
  EXPECT_NE(error_of({"duration"}).find("expected KEY=VALUE"), std::string::npos);
  EXPECT_NE(error_of({"duration="}).find("missing VALUE"), std::string::npos);
  EXPECT_NE(error_of({"ik.tolerance.position=[0.01, 0.02]"}).find("list of 3 numbers"), std::string::npos);
}

TEST(ResolvedScenario, ReadsBackToTheSameScenario) {
  const fs::path file = fs::path(DUET_SOURCE_DIR) / "scenarios" / "e1_tracking_constrained.yaml";
  const Scenario a = load_scenario(file.string(), {"ik.spring.force=[1, 2, 3, 0, 0, 0]"});
  const fs::path copy = fs::temp_directory_path() / "duet_resolved_roundtrip.yaml";
  std::ofstream(copy) << a.resolved_yaml();
  const Scenario b = load_scenario(copy.string());
  EXPECT_EQ(a.resolved_yaml(), b.resolved_yaml());
  EXPECT_EQ(b.ik.spring_f[2], 3.0);
  fs::remove(copy);
}

}  // namespace
}  // namespace duet::app
