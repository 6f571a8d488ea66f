#include "view_options.hpp"

namespace duet::app {

void add_view_options(CLI::App& cmd, RenderSettings& render) {
  cmd.add_option("--camera", render.camera, "Camera of the MJCF (front, side, head_rgb, ...)")->capture_default_str();
  cmd.add_option("--width", render.width, "Frame width in pixels (even for video)")
      ->check(CLI::Range(16, 4096))->capture_default_str();
  cmd.add_option("--height", render.height, "Frame height in pixels (even for video)")
      ->check(CLI::Range(16, 4096))->capture_default_str();
  cmd.add_flag("--ghost", render.ghost, "Draw the IK reference posture as a translucent ghost");
  cmd.add_flag("--self-collision", render.self_collision,
               "Draw the self-collision proxies and mark the plant's closest pair (a scenario that reports self-collision)");
}

}  // namespace duet::app
