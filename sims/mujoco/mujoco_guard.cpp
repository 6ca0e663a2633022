#include "mujoco_guard.hpp"

#include <mujoco/mujoco.h>

#include <cstring>
#include <stdexcept>
#include <string>

namespace zmpctl::mujoco {

namespace {

void copy(char* dst, std::size_t n, const char* msg) noexcept {
  std::strncpy(dst, msg ? msg : "", n - 1);
  dst[n - 1] = '\0';
}

[[noreturn]] void on_error(const char* msg) {
  GuardState& g = guard_state();
  copy(g.error, sizeof g.error, msg);
  if (g.target) std::longjmp(*g.target, 1);
  // Outside a guarded call (MuJoCo called from code that did not expect an error): a C++
  // exception, caught by the backend's catch-all or the host.
  throw std::runtime_error(std::string("mujoco: ") + g.error);
}

void on_warning(const char* msg) {
  GuardState& g = guard_state();
  copy(g.warning, sizeof g.warning, msg);
  ++g.warnings;
}

}  // namespace

GuardState& guard_state() noexcept {
  thread_local GuardState state;
  return state;
}

void install_handlers() noexcept {
  mju_user_error = on_error;
  mju_user_warning = on_warning;
}

}  // namespace zmpctl::mujoco
