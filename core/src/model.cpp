#include "zmpctl/model.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

#include "actuator_block.hpp"
#include "json_reader.hpp"
#include "json_text.hpp"

namespace zmpctl {

using detail::JsonReader;
using detail::Range;

namespace {

template <class T>
std::size_t index_by_name(const std::vector<T>& items, const std::string& name) {
  for (std::size_t i = 0; i < items.size(); ++i)
    if (items[i].name == name) return i;
  return RobotModel::npos;
}

template <class T>
std::vector<std::string> names_of(const std::vector<T>& items) {
  std::vector<std::string> out;
  for (const auto& i : items) out.push_back(i.name);
  return out;
}

/// Resolve a name that refers to an item of @p items; records an issue if unknown.
template <class T>
std::size_t resolve(JsonReader& r, const std::string& key, const std::vector<T>& items, const char* what) {
  const std::string name = r.string(key, std::nullopt);
  if (name.empty()) return 0;
  const std::size_t i = index_by_name(items, name);
  if (i == RobotModel::npos) {
    const std::string near = did_you_mean_hint(name, names_of(items));
    r.error(key, std::string("unknown ") + what, std::string("the name of one of the ") + what + "s",
            "\"" + name + "\"", near);
    return 0;
  }
  return i;
}

/// Names of links, joints, cells and feet become CSV columns ("q.<joint>"), dotted --set keys
/// and signal names ("foot.<foot>.cop"): letters, digits, '_' and '-' only.
std::string checked_name(JsonReader& r) {
  std::string name = r.string("name", std::nullopt);
  const bool plain = !name.empty() && name.size() <= 64 && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
  if (!plain && r.has("name") && r.raw("name")->is_string())
    r.error("name", "invalid name", "1 to 64 letters, digits, '_' or '-'", detail::describe_json(*r.raw("name")),
            "names become log columns (q.<joint>) and --set keys; e.g. \"hip_left\"");
  return name;
}

}  // namespace

RobotModel RobotModel::from_json(const nlohmann::json& doc, const std::string& file, const std::string& prefix) {
  IssueList issues;
  RobotModel m;
  JsonReader root(doc, file, prefix, issues);
  m.source_file_ = file;
  m.pointer_prefix_ = prefix;
  m.name_ = root.string("name", std::nullopt);
  root.allow("description");

  auto check_unique = [&](const std::string& list, const std::vector<std::string>& names) {
    for (std::size_t i = 0; i < names.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (names[i] == names[j])
          issues.add({file, prefix + "/" + list + "/" + std::to_string(i) + "/name", "duplicate name",
                      "a name not used before in " + list, "\"" + names[i] + "\"", "rename one of them"});
  };
  auto array_of = [&](const char* key, std::size_t max, bool required) -> const nlohmann::json* {
    const nlohmann::json* a = root.raw(key);
    if (!a) {
      if (required) root.error(key, "missing required key", "an array", "nothing");
      return nullptr;
    }
    if (!a->is_array()) {
      root.error(key, "wrong type", "an array", detail::describe_json(*a));
      return nullptr;
    }
    if (a->size() > max) {
      root.error(key, "too many entries", "at most " + std::to_string(max), std::to_string(a->size()),
                 "zmpctl is built for planar robots of this size (types/limits.hpp)");
      return nullptr;
    }
    return a;
  };

  if (const auto* links = array_of("links", kMaxLinks, true)) {
    for (std::size_t i = 0; i < links->size(); ++i) {
      JsonReader r((*links)[i], file, root.pointer_of("links") + "/" + std::to_string(i), issues);
      Link l;
      l.name = checked_name(r);
      l.mass_kg = r.number("mass_kg", std::nullopt, Range::positive(), "masses are in kg and must be > 0");
      l.inertia_kgm2 = r.number("inertia_kgm2", std::nullopt, Range::positive(), "inertia about the CoM in kg m^2");
      l.com_m = r.vec2("com_m", std::nullopt);
      r.allow("description");
      r.finish();
      m.links_.push_back(l);
    }
    if (links->empty()) root.error("links", "empty", "at least one link", "none");
    check_unique("links", names_of(m.links_));
  }
  if (!issues.empty()) {
    // The rest refers to the links by name: stop here, without calling the keys not read
    // yet unknown (one bad value, one error).
    for (const char* later : {"joints", "load_cells", "feet"}) root.allow(later);
    root.finish();
    issues.throw_if_any();
  }

  if (const auto* joints = array_of("joints", kMaxJoints, true)) {
    for (std::size_t i = 0; i < joints->size(); ++i) {
      JsonReader r((*joints)[i], file, root.pointer_of("joints") + "/" + std::to_string(i), issues);
      Joint j;
      j.name = checked_name(r);
      j.parent = resolve(r, "parent", m.links_, "link");
      j.child = resolve(r, "child", m.links_, "link");
      j.anchor_m = r.vec2("anchor_m", std::nullopt);
      j.angle_sign = r.number("angle_sign", 1.0, Range::between(-1.0, 1.0));
      if (j.angle_sign != 1.0 && j.angle_sign != -1.0)
        r.error("angle_sign", "invalid value", "1 or -1", std::to_string(j.angle_sign));
      j.angle_offset_rad = r.number("angle_offset_rad", 0.0, Range::between(-7.0, 7.0), "radians");
      j.torque_limit_nm = r.number("torque_limit_nm", std::numeric_limits<double>::infinity(), Range::positive());
      if (r.has("angle_limits_rad")) {
        const Vec2 lim = r.vec2("angle_limits_rad", Vec2{});
        if (!(lim.x < lim.y))
          r.error("angle_limits_rad", "invalid limits", "[min, max] with min < max",
                  "[" + std::to_string(lim.x) + ", " + std::to_string(lim.y) + "]");
        j.angle_min_rad = lim.x;
        j.angle_max_rad = lim.y;
      }
      // The drive as built (docs/model.md §6); without the block an ideal torque source, as before.
      j.has_actuator = detail::read_actuator_block(r, j.actuator);
      r.allow("description");
      r.finish();
      if (j.parent == j.child && m.links_.size() > 1 && r.has("child"))
        r.error("child", "a joint cannot connect a link to itself", "another link", m.links_[j.child].name);
      m.joints_.push_back(j);
    }
    check_unique("joints", names_of(m.joints_));
  }

  if (const auto* cells = array_of("load_cells", kMaxCells, true)) {
    for (std::size_t i = 0; i < cells->size(); ++i) {
      JsonReader r((*cells)[i], file, root.pointer_of("load_cells") + "/" + std::to_string(i), issues);
      LoadCell c;
      c.name = checked_name(r);
      c.link = resolve(r, "link", m.links_, "link");
      c.position_m = r.vec2("position_m", std::nullopt);
      r.allow("description");
      r.finish();
      m.cells_.push_back(c);
    }
    check_unique("load_cells", names_of(m.cells_));
  }

  if (const auto* feet = array_of("feet", kMaxFeet, true)) {
    for (std::size_t i = 0; i < feet->size(); ++i) {
      JsonReader r((*feet)[i], file, root.pointer_of("feet") + "/" + std::to_string(i), issues);
      Foot f;
      f.name = checked_name(r);
      f.link = resolve(r, "link", m.links_, "link");
      f.inner_cell = resolve(r, "inner_cell", m.cells_, "load cell");
      f.outer_cell = resolve(r, "outer_cell", m.cells_, "load cell");
      const std::string side = r.string("side", "center", {"left", "right", "center"});
      f.side = side == "left" ? Side::left : side == "right" ? Side::right : Side::center;
      r.allow("description");
      r.finish();
      if (issues.empty()) {
        if (m.cells_[f.inner_cell].link != f.link || m.cells_[f.outer_cell].link != f.link)
          r.error("", "the foot's cells must be on the foot's link", "cells on link \"" + m.links_[f.link].name + "\"",
                  "cells on other links");
        if (f.inner_cell == f.outer_cell)
          r.error("outer_cell", "inner and outer cell are the same", "two different cells",
                  m.cells_[f.outer_cell].name);
      }
      m.feet_.push_back(f);
    }
  }
  root.finish();
  issues.throw_if_any();

  // Tree structure: each link is the child of at most one joint, exactly one root, connected.
  const std::size_t n = m.links_.size();
  m.parent_joint_.assign(n, npos);
  for (std::size_t j = 0; j < m.joints_.size(); ++j) {
    const std::size_t c = m.joints_[j].child;
    if (m.parent_joint_[c] != npos)
      issues.add({file, prefix + "/joints/" + std::to_string(j) + "/child", "link has two parent joints",
                  "each link to be the child of at most one joint (a tree; loops close through contacts)",
                  "\"" + m.links_[c].name + "\" is also the child of \"" + m.joints_[m.parent_joint_[c]].name + "\"",
                  ""});
    m.parent_joint_[c] = j;
  }
  issues.throw_if_any();
  std::vector<std::size_t> roots;
  for (std::size_t l = 0; l < n; ++l)
    if (m.parent_joint_[l] == npos) roots.push_back(l);
  if (roots.size() != 1)
    issues.add({file, prefix + "/joints", "the joints do not form one tree",
                "exactly one root link (a link that is no joint's child)", std::to_string(roots.size()) + " roots",
                "connect every link by a joint"});
  issues.throw_if_any();
  // Breadth-first order from the root.
  m.order_.push_back(roots.front());
  for (std::size_t k = 0; k < m.order_.size(); ++k)
    for (std::size_t j = 0; j < m.joints_.size(); ++j)
      if (m.joints_[j].parent == m.order_[k]) m.order_.push_back(m.joints_[j].child);
  if (m.order_.size() != n)
    issues.add({file, prefix + "/joints", "the joints contain a cycle or leave links unconnected",
                "a tree over all " + std::to_string(n) + " links", std::to_string(m.order_.size()) + " reachable", ""});
  // Each foot's ankle joint: the joint connecting the foot link to the rest.
  for (std::size_t i = 0; i < m.feet_.size(); ++i) {
    Foot& f = m.feet_[i];
    f.ankle_joint = npos;
    for (std::size_t j = 0; j < m.joints_.size(); ++j)
      if (m.joints_[j].child == f.link || m.joints_[j].parent == f.link) {
        if (f.ankle_joint != npos)
          issues.add({file, prefix + "/feet/" + std::to_string(i), "a foot must be attached by exactly one joint",
                      "one joint at the foot link", "several", ""});
        f.ankle_joint = j;
      }
    if (f.ankle_joint == npos && !m.joints_.empty())
      issues.add({file, prefix + "/feet/" + std::to_string(i), "a foot must be attached by exactly one joint",
                  "one joint at the foot link", "none", ""});
  }
  issues.throw_if_any();
  return m;
}

RobotModel RobotModel::from_file(const std::string& path) {
  const std::string text =
      detail::read_config_file(path, "check the path (relative paths are relative to the scenario file)");
  return from_json(detail::parse_strict(text, path), path);
}

std::size_t RobotModel::joint_index(const std::string& n) const noexcept { return index_by_name(joints_, n); }
std::size_t RobotModel::link_index(const std::string& n) const noexcept { return index_by_name(links_, n); }
std::size_t RobotModel::cell_index(const std::string& n) const noexcept { return index_by_name(cells_, n); }
std::size_t RobotModel::foot_index(const std::string& n) const noexcept { return index_by_name(feet_, n); }
std::vector<std::string> RobotModel::joint_names() const { return names_of(joints_); }
std::vector<std::string> RobotModel::cell_names() const { return names_of(cells_); }
std::vector<std::string> RobotModel::link_names() const { return names_of(links_); }
std::vector<std::string> RobotModel::foot_names() const { return names_of(feet_); }

double RobotModel::total_mass_kg() const noexcept {
  double m = 0.0;
  for (const auto& l : links_) m += l.mass_kg;
  return m;
}

}  // namespace zmpctl
