#include "mujoco_mjcf.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include "mujoco_drives.hpp"

namespace zmpctl::mujoco {

namespace {

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
std::string vec3(double x, double y, double z) { return num(x) + " " + num(y) + " " + num(z); }

std::string soft(const SoftConstraint& s) {
  return " solref=\"" + num(s.time_constant_s) + " " + num(s.damping_ratio) + "\" solimp=\"" + num(s.impedance_min) +
         " " + num(s.impedance_max) + " " + num(s.impedance_width_m) + " 0.5 2\"";
}

/// The drive's mechanics on a hinge (README "Drives"): the reflected rotor inertia as armature
/// (kinetic energy N² J_r q'² / 2 on the hinge's coordinate), the viscous friction as joint
/// damping (MuJoCo's Euler integrates it implicitly) and the breakaway / Coulomb bound as friction
/// loss with the stiffest solver parameters MuJoCo admits (the bound is switched per step,
/// mujoco_drives.cpp). Written on the link's hinge when rigid, on the rotor's when compliant.
std::string drive_attributes(const Actuator& a, const MujocoParams& p) {
  const FrictionLossSoftness s = friction_loss_softness(p);
  return " armature=\"" + num(a.reflected_inertia_kgm2()) + "\" damping=\"" + num(a.viscous_nms_per_rad) +
         "\" frictionloss=\"" + num(breakaway_nm(a)) + "\" solreffriction=\"" + num(s.time_constant_s) +
         " 1\" solimpfriction=\"" + num(s.impedance) + " " + num(s.impedance) + " 0.001 0.5 2\"";
}

struct Writer {
  const RobotModel& m;
  const Environment& env;
  const MujocoParams& p;
  std::vector<std::vector<std::size_t>> children;  // joints whose parent is the link
  std::string out;

  void body(std::size_t link, Vec2 parent_com, std::size_t joint, int depth) {
    const Link& l = m.links()[link];
    const std::string pad(static_cast<std::size_t>(2 * depth), ' ');
    // Body frame at the CoM, unrotated in the reference pose.
    out += pad + "<body name=\"" + body_name(link) + "\" pos=\"" +
           vec3(l.com_m.x - parent_com.x, l.com_m.y - parent_com.y, 0.0) + "\">\n";
    out += pad + "  <inertial pos=\"0 0 0\" mass=\"" + num(l.mass_kg) + "\" diaginertia=\"" +
           vec3(l.inertia_kgm2, l.inertia_kgm2, l.inertia_kgm2) + "\"/>\n";
    if (joint == RobotModel::npos) {
      out += pad + "  <joint name=\"" + kRootSlideX + "\" type=\"slide\" axis=\"1 0 0\" pos=\"0 0 0\"/>\n";
      out += pad + "  <joint name=\"" + kRootSlideY + "\" type=\"slide\" axis=\"0 1 0\" pos=\"0 0 0\"/>\n";
      out += pad + "  <joint name=\"" + kRootHinge + "\" type=\"hinge\" axis=\"0 0 1\" pos=\"0 0 0\"/>\n";
    } else {
      const Vec2 a = m.joints()[joint].anchor_m - l.com_m;
      const Joint& jt = m.joints()[joint];
      const bool rigid_drive = jt.has_actuator && !jt.actuator.compliant();
      out += pad + "  <joint name=\"" + joint_name(joint) + "\" type=\"hinge\" axis=\"0 0 1\" pos=\"" +
             vec3(a.x, a.y, 0.0) + "\"" + (rigid_drive ? drive_attributes(jt.actuator, p) : std::string()) + "/>\n";
    }
    const double r = p.contact_sphere_radius_m;
    for (std::size_t c = 0; c < m.load_cells().size(); ++c) {
      const LoadCell& cell = m.load_cells()[c];
      if (cell.link != link) continue;
      const Vec2 at = cell.position_m + Vec2{0.0, r} - l.com_m;
      // contype 0 / conaffinity 1: touches only geoms with contype 1 (the ground), never
      // another cell or link (MuJoCo collides a pair if contype & conaffinity is non-zero
      // either way round).
      out += pad + "  <geom name=\"" + cell_geom_name(c) + "\" type=\"sphere\" size=\"" + num(r) + "\" pos=\"" +
             vec3(at.x, at.y, 0.0) + "\" contype=\"0\" conaffinity=\"1\" condim=\"3\" friction=\"" + num(env.friction) +
             " 0 0\"" + soft(p.contact) + " mass=\"0\"/>\n";
    }
    for (const std::size_t j : children[link]) {
      const Joint& jt = m.joints()[j];
      if (!jt.has_actuator || !jt.actuator.compliant()) continue;
      // The rotor of a compliant drive (model.hpp item 7): a hinge of its own on this (the parent)
      // link at the joint's anchor, carrying the drive's mechanics; its body is a placeholder of
      // kRotorBodyMass_kg (MuJoCo refuses a moving body below mjMINVAL), so the rotor's inertia is
      // exactly the armature N² J_r, as for a rigid drive.
      const Vec2 at = jt.anchor_m - l.com_m;
      const std::string tiny = num(kRotorBodyMass_kg);
      out += pad + "  <body name=\"" + rotor_name(j) + "\" pos=\"" + vec3(at.x, at.y, 0.0) + "\">\n";
      out += pad + "    <inertial pos=\"0 0 0\" mass=\"" + tiny + "\" diaginertia=\"" + tiny + " " + tiny + " " + tiny +
             "\"/>\n";
      out += pad + "    <joint name=\"" + rotor_name(j) + "\" type=\"hinge\" axis=\"0 0 1\" pos=\"0 0 0\"" +
             drive_attributes(jt.actuator, p) + "/>\n";
      out += pad + "  </body>\n";
    }
    for (const std::size_t j : children[link]) body(m.joints()[j].child, l.com_m, j, depth + 1);
    out += pad + "</body>\n";
  }
};

}  // namespace

std::string make_mjcf(const RobotModel& model, const Environment& environment, const MujocoParams& params) {
  Writer w{model, environment, params, std::vector<std::vector<std::size_t>>(model.links().size()), {}};
  for (std::size_t j = 0; j < model.joints().size(); ++j) w.children[model.joints()[j].parent].push_back(j);
  const Vec2 g = environment.gravity_vector();
  const char* integrator = params.integrator == IntegratorKind::rk4        ? "RK4"
                           : params.integrator == IntegratorKind::implicit ? "implicit"
                                                                           : "Euler";
  std::string& o = w.out;
  o += "<mujoco model=\"zmpctl\">\n";
  o += "  <compiler angle=\"radian\" inertiafromgeom=\"false\" coordinate=\"local\" boundmass=\"0\" "
       "boundinertia=\"0\"/>\n";
  o += "  <option timestep=\"" + num(params.physics_step_s) + "\" gravity=\"" + vec3(g.x, g.y, 0.0) +
       "\" integrator=\"" + integrator + "\" iterations=\"" + std::to_string(params.solver_iterations) +
       "\" tolerance=\"" + num(params.solver_tolerance) + "\" impratio=\"" + num(params.impratio) + "\" cone=\"" +
       (params.elliptic_cone ? "elliptic" : "pyramidal") + "\" jacobian=\"dense\">\n";
  // No joint limits; damping, armature and friction loss only on the hinges of drives. Warm starts stay on
  // (deterministic: they depend only on the previous step).
  o += "    <flag energy=\"disable\"/>\n";
  o += "  </option>\n";
  o += "  <size nconmax=\"" + std::to_string(4 * model.load_cells().size() + 8) + "\" njmax=\"" +
       std::to_string(12 * model.load_cells().size() + 6 * model.feet().size() + 32 + friction_rows(model)) + "\"/>\n";
  o += "  <worldbody>\n";
  // Ground plane y = 0 with normal +y; contype 1, conaffinity 0 (touched by the cells only).
  o += std::string("    <geom name=\"") + kGroundGeom +
       "\" type=\"plane\" size=\"0 0 1\" pos=\"0 0 0\" zaxis=\"0 1 0\" contype=\"1\" conaffinity=\"0\" "
       "condim=\"3\" friction=\"" +
       num(environment.friction) + " 0 0\"" + soft(params.contact) + "/>\n";
  w.body(model.root_link(), Vec2{0.0, 0.0}, RobotModel::npos, 2);
  o += "  </worldbody>\n";
  if (!model.feet().empty()) {
    o += "  <equality>\n";
    for (std::size_t f = 0; f < model.feet().size(); ++f)
      o += "    <weld name=\"" + weld_name(f) + "\" body1=\"world\" body2=\"" + body_name(model.feet()[f].link) +
           "\" active=\"false\"" + soft(params.weld) + "/>\n";
    o += "  </equality>\n";
  }
  o += "</mujoco>\n";
  return o;
}

}  // namespace zmpctl::mujoco
