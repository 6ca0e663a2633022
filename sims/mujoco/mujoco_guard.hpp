#pragma once
// MuJoCo's error and warning handlers, process-wide (mju_user_error / mju_user_warning).
// MuJoCo's default error handler prints and calls exit(); ours must not return either: inside
// a guarded call it longjmps back to the guard (MuJoCo is C, so no C++ exception crosses its
// frames), outside one it throws. Warnings are copied into a per-thread buffer. Nothing here
// allocates.
#include <csetjmp>
#include <cstddef>

namespace zmpctl::mujoco {

/// Install the handlers (idempotent; called by every backend constructor).
void install_handlers() noexcept;

/// The guard of the calling thread: where the error handler jumps to and the last messages.
struct GuardState {
  std::jmp_buf* target = nullptr;  ///< set while a guarded call runs
  char error[512] = {};            ///< the last mju_error message
  char warning[512] = {};          ///< the last mju_warning message
  unsigned long warnings = 0;      ///< warnings seen on this thread
};
GuardState& guard_state() noexcept;

/// Run @p f (whose locals must all be trivially destructible: a longjmp skips destructors).
/// Returns false, with guard_state().error set, if MuJoCo raised an error inside it.
template <class F>
bool guarded(F&& f) noexcept {
  GuardState& g = guard_state();
  std::jmp_buf here;
  std::jmp_buf* const outer = g.target;
  g.target = &here;
  if (setjmp(here) != 0) {
    g.target = outer;
    return false;
  }
  f();
  g.target = outer;
  return true;
}

}  // namespace zmpctl::mujoco
