#pragma once
#include <cstdint>
// Process-wide ODE set-up: dInitODE2 once, per-thread data, and error handlers that turn
// ODE's fatal errors and messages into C++ exceptions (never abort the host).
#include <stdexcept>

namespace zmpctl::ode {

/// Thrown by the ODE error, debug and message handlers.
class EngineError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Initialise ODE once per process (thread-safe) and install the handlers; throws
/// std::runtime_error if ODE is not a double-precision build or cannot be initialised.
void ensure_ode_initialised();
/// ODE warnings (dMessage) seen on this thread, and the last one ("" if none).
std::uint64_t warning_count() noexcept;
const char* last_warning() noexcept;

/// Allocate ODE's thread-local data for the calling thread (a no-op after the first call
/// in that thread). Needed before collision calls in any thread that steps a world.
void ensure_ode_thread_data();

}  // namespace zmpctl::ode
