#pragma once
// MuJoCo 2.2.2's default fatal-error handler writes MUJOCO_LOG.TXT into the working directory,
// waits on stdin and exits (SPEC §7). install_mujoco_handlers() replaces it, once per process,
// with one that throws duet::RuntimeFailure (the error callback must not return), and routes
// warnings to a thread-local list that the plant reads after every step.

#include <string>
#include <vector>

namespace duet::sim {

void install_mujoco_handlers();

// Warnings MuJoCo printed through mju_warning since the last call; the list is cleared.
std::vector<std::string> take_mujoco_warnings();

}  // namespace duet::sim
