#include "ode_runtime.hpp"

#include <ode/ode.h>

#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>
#include <type_traits>

static_assert(std::is_same_v<dReal, double>, "zmpctl needs ODE built in double precision (dDOUBLE)");

namespace zmpctl::ode {

namespace {

[[noreturn]] void throw_engine_error(const char* kind, int errnum, const char* msg, va_list ap) {
  char text[512];
  std::vsnprintf(text, sizeof text, msg ? msg : "(no message)", ap);
  throw EngineError(std::string("ODE ") + kind + " " + std::to_string(errnum) + ": " + text);
}

// ODE calls these from inside dWorldStep and friends; ODE is C++ built with unwind tables,
// so an exception propagates to the backend, which reports Status::engine_error.
void on_error(int errnum, const char* msg, va_list ap) { throw_engine_error("error", errnum, msg, ap); }
void on_debug(int errnum, const char* msg, va_list ap) { throw_engine_error("debug", errnum, msg, ap); }
// Messages are ODE's warnings: it goes on after them (e.g. "LCP internal error, s <= 0" when
// the Dantzig solver meets a degenerate contact set, and uses its best solution for that step).
// They are counted and the last one kept, not turned into a fault.
thread_local std::uint64_t g_warnings = 0;
thread_local char g_last_warning[256] = "";
void on_message(int errnum, const char* msg, va_list ap) {
  ++g_warnings;
  const int n = std::snprintf(g_last_warning, sizeof g_last_warning, "ODE message %d: ", errnum);
  if (n > 0 && static_cast<std::size_t>(n) < sizeof g_last_warning)
    std::vsnprintf(g_last_warning + n, sizeof g_last_warning - static_cast<std::size_t>(n), msg ? msg : "", ap);
}

}  // namespace

std::uint64_t warning_count() noexcept { return g_warnings; }
const char* last_warning() noexcept { return g_last_warning; }

void ensure_ode_initialised() {
  static std::once_flag once;
  static bool ok = false;
  std::call_once(once, [] {
    dSetErrorHandler(&on_error);
    dSetDebugHandler(&on_debug);
    dSetMessageHandler(&on_message);
    ok = dInitODE2(0) != 0 && dCheckConfiguration("ODE_double_precision") == 1;
  });
  if (!ok) throw std::runtime_error("ode: dInitODE2 failed or ODE is not a double-precision build");
  ensure_ode_thread_data();
}

void ensure_ode_thread_data() {
  thread_local bool allocated = false;
  if (!allocated) {
    if (dAllocateODEDataForThread(dAllocateMaskAll) == 0)
      throw std::runtime_error("ode: dAllocateODEDataForThread failed");
    allocated = true;
  }
}

}  // namespace zmpctl::ode
