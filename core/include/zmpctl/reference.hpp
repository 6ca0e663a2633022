#pragma once
/// @file A sample of a reference signal: value and rate (for velocity feed-forward).
namespace zmpctl {

struct RefSample {
  double value = 0.0;
  double rate = 0.0;  ///< d(value)/dt
};

}  // namespace zmpctl
