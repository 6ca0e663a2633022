#pragma once
/// @file Fixed capacities of the per-tick data types. Every per-tick buffer is a
/// std::array of these sizes, so a control tick never allocates.
#include <cstddef>

namespace zmpctl {

inline constexpr std::size_t kMaxJoints = 8;      ///< joints of one robot
inline constexpr std::size_t kMaxLinks = 8;       ///< rigid links of one robot
inline constexpr std::size_t kMaxCells = 8;       ///< load cells (contact points)
inline constexpr std::size_t kMaxFeet = 2;        ///< feet (ground-contacting links)
inline constexpr std::size_t kMaxReferences = 4;  ///< reference channels of one law

}  // namespace zmpctl
