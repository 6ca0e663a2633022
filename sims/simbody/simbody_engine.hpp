#pragma once
// The SimTK side of the Simbody backend behind a plain interface. Simbody 3.7's headers do not
// compile as C++20 (its index types' operator== become ambiguous with C++20's reversed
// candidates), so the files that include them (simbody_engine.cpp, robot_forces.cpp,
// planar_weld.cpp) are built as C++17 and this header uses only C++17-clean zmpctl headers.
#include <array>
#include <memory>
#include <string>

#include "simbody_params.hpp"
#include "zmpctl/environment.hpp"
#include "zmpctl/model.hpp"
#include "zmpctl/types/limits.hpp"
#include "zmpctl/types/vec2.hpp"

namespace zmpctl::simbody {

/// Outcome of the plausibility check after a step.
enum class Health { ok, not_finite, runaway };

/// A SimTK MultibodySystem built from a RobotModel in the reference pose, its state and
/// integrator. Methods that call SimTK may throw std::exception (SimTK::Exception::Base); the
/// backend turns that into a Status on the per-tick path.
class Engine {
 public:
  /// Build the system: a Planar mobilizer on each root link, Pin mobilizers for the joints,
  /// gravity g_vec (docs/model.md §1.4), the robot force element and a disabled planar weld per foot.
  Engine(const RobotModel& model, const Environment& environment, const SimbodyParams& params,
         std::size_t external_link);
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  /// Place the links at @p poses (link frames in Ground) with engine hinge angles @p q, at rest;
  /// weld every foot where it stands if @p weld_feet; start the integrator. Throws if the tree
  /// does not reproduce the poses (inconsistent forward kinematics).
  void place(const std::array<Pose2, kMaxLinks>& poses, const std::array<double, kMaxJoints>& q,
             const std::array<double, 3>& root_u, const std::array<double, kMaxJoints>& u, bool weld_feet);

  /// Hinge torques u (child +u, parent −u), held until the next call. No allocation.
  void set_hinge_torques(const std::array<double, kMaxJoints>& u) noexcept;
  /// Switch a foot's weld (touchdown: at its current pose, with a plastic impulse). Allocates.
  void set_weld(std::size_t foot, bool on);
  bool welded(std::size_t foot) const noexcept { return welded_[foot]; }

  /// Integrate exactly @p dt_s with the torques held, then update friction anchors and cells.
  void advance(double dt_s);
  Health check() const;

  double time_s() const;
  double q(std::size_t joint) const;
  double u(std::size_t joint) const;
  const std::array<double, kMaxCells>& cell_forces_n() const noexcept { return cell_force_n_; }
  void link_poses(std::array<Pose2, kMaxLinks>& poses) const;

  // The model as built, read back from the system at the last place().
  double built_mass_kg(std::size_t link) const noexcept { return mass_kg_[link]; }
  double built_inertia_kgm2(std::size_t link) const noexcept { return inertia_kgm2_[link]; }
  Vec2 built_com_m(std::size_t link) const noexcept { return com_m_[link]; }
  Vec2 built_cell_m(std::size_t cell) const noexcept { return cell_m_[cell]; }

  /// "" or a summary of integrator trouble (error-test / convergence failures) so far.
  std::string warnings() const;

  /// Run-time version of the Simbody library, "major.minor.build".
  static std::string version();

 private:
  struct Impl;
  void integrate(double dt_s);  // one lockstep interval, no retry
  void after_step();

  const RobotModel& model_;
  SimbodyParams params_;
  std::unique_ptr<Impl> impl_;
  std::array<bool, kMaxFeet> welded_{};
  std::array<double, kMaxCells> cell_force_n_{};
  std::array<double, kMaxLinks> mass_kg_{};
  std::array<double, kMaxLinks> inertia_kgm2_{};
  std::array<Vec2, kMaxLinks> com_m_{};
  std::array<Vec2, kMaxCells> cell_m_{};
};

}  // namespace zmpctl::simbody
