// Bad scenario input: every file of the corpus tests/data/bad_scenarios/ is refused with the
// message its first line announces (file:line:column, the key, what was expected), and the
// command exits 2 without writing anything.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>

#include "duet/error.hpp"
#include "scenario.hpp"

namespace duet::app {
namespace {

namespace fs = std::filesystem;

std::string expected_fragment(const fs::path& file) {
  std::ifstream in(file);
  std::string first;
  std::getline(in, first);
  const std::string tag = "# expect: ";
  return first.rfind(tag, 0) == 0 ? first.substr(tag.size()) : "";
}

std::vector<fs::path> corpus() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(DUET_TEST_DATA_DIR) / "bad_scenarios"))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(BadScenarioInput, EveryCorpusFileIsRefusedWithItsMessage) {
  const auto files = corpus();
  ASSERT_GE(files.size(), 25u);
  int tried = 0;
  for (const fs::path& f : files) {
    const std::string fragment = expected_fragment(f);
    ASSERT_FALSE(fragment.empty()) << f << " has no '# expect: ' first line";
    try {
      load_scenario(f.string());
      ADD_FAILURE() << f << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
          << f.filename() << "\n  message:  " << e.what() << "\n  expected: " << fragment;
    }
    ++tried;
  }
  std::printf("bad scenario corpus: %d files tried\n", tried);
}

TEST(BadScenarioInput, TheCommandExitsTwoAndWritesNothing) {
  const fs::path out = fs::temp_directory_path() / "duet_bad_input_run";
  fs::remove_all(out);
  for (const fs::path& f : corpus()) {
    const std::string cmd = std::string(DUET_BINARY) + " run '" + f.string() + "' --quiet --out '" + out.string() +
                            "' 2>/dev/null";
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status)) << f;
    EXPECT_EQ(WEXITSTATUS(status), 2) << f;
    EXPECT_FALSE(fs::exists(out)) << f << " left a results folder";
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
  EXPECT_DOUBLE_EQ(s.tolerance_position.y(), 0.02);
  EXPECT_DOUBLE_EQ(s.tolerance_orientation.x(), M_PI / 180.0);
  EXPECT_EQ(s.mode, "task");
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
  EXPECT_EQ(b.spring_force[2], 3.0);
  fs::remove(copy);
}

}  // namespace
}  // namespace duet::app
