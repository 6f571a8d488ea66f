#include "collision_spec.hpp"

#include <filesystem>

#include "duet/error.hpp"
#include "yaml_reader.hpp"

namespace duet::app {
namespace {

std::string link_name(const YamlReader& r, const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar() || n.Scalar().empty()) r.fail(n, path, "expected a link name");
  return n.Scalar();
}

}  // namespace

collision::CollisionSpec read_collision_spec(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path, "", "no such file (self-collision model)");
  const YamlReader r = YamlReader::from_file(path);
  const YAML::Node& root = r.root();
  if (!root.IsMap()) throw InputError(path, "", "expected a map with links, min_chain_distance, exclude");
  r.check_map(root, "", {"links", "min_chain_distance", "exclude"});
  collision::CollisionSpec spec;
  const YAML::Node links = root["links"];
  if (!links || !links.IsSequence() || links.size() == 0) r.fail(links ? links : root, "links", "expected a list of link names");
  for (std::size_t i = 0; i < links.size(); ++i)
    spec.links.push_back(link_name(r, links[i], "links." + std::to_string(i)));
  spec.min_chain_distance = r.integer(root, "", "min_chain_distance", 3, 2, 1000);
  if (const YAML::Node ex = root["exclude"]) {
    if (!ex.IsSequence()) r.fail(ex, "exclude", "expected a list of [link, link] pairs");
    for (std::size_t i = 0; i < ex.size(); ++i) {
      const std::string p = "exclude." + std::to_string(i);
      if (!ex[i].IsSequence() || ex[i].size() != 2) r.fail(ex[i], p, "expected a pair [link, link]");
      spec.exclude.emplace_back(link_name(r, ex[i][0], p + ".0"), link_name(r, ex[i][1], p + ".1"));
    }
  }
  return spec;
}

}  // namespace duet::app
