#pragma once
// The plausible range of a simulated body's state, which every simulated backend checks after
// each physics step; beyond it the simulation has blown up and the backend latches
// Status::runaway with ZMPCTL_RUNAWAY_MESSAGE (after "<engine>: "). (Splitting dt into steps
// and the fault latch itself are the base Backend's: core/src/backend.cpp.)

namespace zmpctl {

inline constexpr double kMaxSpeed_mps = 1e3;
inline constexpr double kMaxAngularSpeed_radps = 1e5;
inline constexpr double kMaxDistance_m = 1e4;
#define ZMPCTL_RUNAWAY_MESSAGE "the state left its plausible range (|v| > 1e3 m/s, |w| > 1e5 rad/s or |x| > 1e4 m)"

}  // namespace zmpctl
