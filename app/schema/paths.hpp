#pragma once
// Where duet finds its own files (models/, scenarios/): $DUET_DATA_DIR if set, else the source tree
// it was built from, else the installed share/duet.

#include <filesystem>
#include <string>

namespace duet::app {

// The absolute path of `relative` (e.g. "models/duet.urdf") inside duet's data folder. A path that
// exists as given (absolute, or relative to the working directory) is returned unchanged.
std::filesystem::path data_path(const std::string& relative);

// The whole contents of the file at `path`, bytes as they are; InputError(path, "", failure) when it
// cannot be opened or read
std::string read_text(const std::filesystem::path& path, const char* failure = "cannot read the file");

}  // namespace duet::app
