#pragma once
// The view options `duet run` and `duet render` share: which camera, the frame size, the ghost.

#include <CLI/CLI.hpp>

#include "frames.hpp"

namespace duet::app {

// --camera, --width, --height, --ghost into `render`
void add_view_options(CLI::App& cmd, RenderSettings& render);

}  // namespace duet::app
