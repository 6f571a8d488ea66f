#include "home_pose.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <filesystem>

#include "duet/error.hpp"
#include "paths.hpp"
#include "yaml_reader.hpp"

namespace duet::app {

const std::vector<std::string>& qp_joint_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v{"torso_yaw", "torso_pitch", "torso_roll"};
    for (const char* side : {"r_", "l_"})
      for (const char* j : {"shoulder_yaw", "shoulder_pitch", "shoulder_roll", "upper_arm_yaw", "elbow_pitch",
                            "forearm_yaw", "wrist_pitch", "wrist_roll"})
        v.push_back(std::string(side) + j);
    return v;
  }();
  return names;
}

std::map<std::string, double> read_home_pose(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path, "", "no such file (home pose)");
  if (!std::filesystem::is_regular_file(path)) throw InputError(path, "", "not a file (home pose: a YAML map of joint name -> value)");
  const std::string text = read_text(path, "cannot read the file (home pose)");
  refuse_anchors(text, path);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(at_mark(path, e.mark), "", "bad YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(path, "", std::string("cannot read the home pose: ") + e.what());
  }
  check_quotes_closed(root, text, path);
  if (!root.IsMap()) throw InputError(path, "", "expected a map of joint name -> value");
  std::map<std::string, double> home;
  for (const auto& kv : root) {
    const YAML::Mark km = kv.first.Mark();
    if (!kv.first.IsScalar())
      throw InputError(at_mark(path, km), "", "a key must be a joint name, not a list or a map");
    const std::string key = kv.first.Scalar();
    const YAML::Mark m = kv.second.Mark();
    const std::string where = at_mark(path, m);
    double x = 0;
    const std::string text = kv.second.IsScalar() ? kv.second.Scalar() : "";
    const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
    if (text.empty() || ec != std::errc() || p != text.data() + text.size() || !std::isfinite(x))
      throw InputError(where, key, "expected a finite number (rad or m)");
    if (!home.emplace(key, x).second) throw InputError(where, key, "duplicate joint");
  }
  return home;
}

}  // namespace duet::app
