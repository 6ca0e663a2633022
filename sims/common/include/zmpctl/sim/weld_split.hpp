#pragma once
// Load-cell forces of a welded foot from the weld reaction (docs/model.md §2.5, generalised to a
// foot with mass): the ground wrench on the foot is replaced by two vertical forces at the
// foot's cells plus a horizontal force along the line through them.
#include "zmpctl/types/vec2.hpp"

namespace zmpctl {

struct CellPair {
  double a = 0.0;
  double b = 0.0;
};

/// @param force_n     ground force on the foot (ground frame)
/// @param torque_nm   ground moment on the foot about @p point (CCW, about +z)
/// @param point       where the force acts for @p torque_nm (e.g. the foot's CoM)
/// @param cell_a/b    cell positions (ground frame)
/// Returns F_a, F_b with F_a + F_b = N = force_n.y and F_a (x_a − x_o) + F_b (x_b − x_o) = M_o,
/// the ground moment about the cells' midpoint o, where the horizontal force has no arm.
/// Tensile (negative) values are returned as they are.
inline CellPair split_vertical_load(Vec2 force_n, double torque_nm, Vec2 point, Vec2 cell_a, Vec2 cell_b) noexcept {
  const Vec2 o = 0.5 * (cell_a + cell_b);
  const double moment_o = torque_nm + cross(point - o, force_n);
  // Moment of the horizontal force acting at the midpoint height is zero, so only the
  // vertical components carry moment_o (exact for cells at equal height).
  const double dx_a = cell_a.x - o.x, dx_b = cell_b.x - o.x;
  const double n = force_n.y;
  const double span = dx_a - dx_b;
  CellPair f;
  if (span == 0.0) {  // degenerate foot: split evenly
    f.a = f.b = 0.5 * n;
    return f;
  }
  f.a = (moment_o - dx_b * n) / span;
  f.b = n - f.a;
  return f;
}

}  // namespace zmpctl
