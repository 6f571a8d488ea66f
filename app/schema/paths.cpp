#include "paths.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "duet/error.hpp"

namespace duet::app {

std::filesystem::path data_path(const std::string& relative) {
  namespace fs = std::filesystem;
  if (fs::exists(relative)) return fs::absolute(relative);
  if (const char* env = std::getenv("DUET_DATA_DIR"); env && *env) return fs::path(env) / relative;
  if (fs::path src = fs::path(DUET_SOURCE_DIR) / relative; fs::exists(src)) return src;
  return fs::path(DUET_INSTALL_DATADIR) / relative;
}

std::string read_text(const std::filesystem::path& path, const char* failure) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", failure);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw InputError(path.string(), "", failure);
  return text.str();
}

}  // namespace duet::app
