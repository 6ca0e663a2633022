#pragma once
/// @file Planar vector and pose used by the engine-neutral model (x lateral, y up).
#include <cmath>

namespace zmpctl {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
/// Rotate @p v counter-clockwise by @p angle_rad (about +z).
inline Vec2 rotate(Vec2 v, double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}

/// Pose of a link frame in the ground frame: a point p_link maps to
/// position + rotate(p_link, angle_rad).
struct Pose2 {
  Vec2 position;
  double angle_rad = 0.0;
  Vec2 apply(Vec2 local) const { return position + rotate(local, angle_rad); }
};

}  // namespace zmpctl
