#include "duet/sim/mujoco_errors.hpp"

#include <mujoco/mujoco.h>

#include <mutex>

#include "duet/error.hpp"

namespace duet::sim {
namespace {

thread_local std::vector<std::string> g_warnings;

[[noreturn]] void on_error(const char* msg) { throw RuntimeFailure(std::string("MuJoCo error: ") + msg); }

void on_warning(const char* msg) { g_warnings.emplace_back(msg); }

}  // namespace

void install_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = on_error;
    mju_user_warning = on_warning;
  });
}

std::vector<std::string> take_mujoco_warnings() {
  std::vector<std::string> out;
  out.swap(g_warnings);
  return out;
}

}  // namespace duet::sim
