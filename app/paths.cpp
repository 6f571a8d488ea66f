#include "paths.hpp"

#include <cstdlib>

namespace duet::app {

std::filesystem::path data_path(const std::string& relative) {
  namespace fs = std::filesystem;
  if (fs::exists(relative)) return fs::absolute(relative);
  if (const char* env = std::getenv("DUET_DATA_DIR"); env && *env) return fs::path(env) / relative;
  if (fs::path src = fs::path(DUET_SOURCE_DIR) / relative; fs::exists(src)) return src;
  return fs::path(DUET_INSTALL_DATADIR) / relative;
}

}  // namespace duet::app
