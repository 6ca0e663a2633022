#include "zmpctl/host/signal.hpp"

namespace zmpctl {

bool SignalRef::resolve(const std::string& name, const RobotModel& model, SignalRef& out) {
  static const std::pair<const char*, Kind> plain[] = {
      {"cop", Kind::cop},     {"cop_valid", Kind::cop_valid},    {"cop_static", Kind::cop_static},
      {"phi", Kind::phi},     {"phi_dot", Kind::phi_dot},        {"com_x", Kind::com_x},
      {"com_y", Kind::com_y}, {"force_total", Kind::force_total}};
  for (const auto& [n, k] : plain)
    if (name == n) {
      out = SignalRef(k, 0);
      return true;
    }
  auto suffix = [&](const std::string& prefix, std::string& rest) {
    if (name.rfind(prefix, 0) != 0) return false;
    rest = name.substr(prefix.size());
    return true;
  };
  std::string rest;
  if (suffix("theta.", rest) || suffix("theta_dot.", rest)) {
    const std::size_t j = model.joint_index(rest);
    if (j == RobotModel::npos) return false;
    out = SignalRef(name[5] == '.' ? Kind::theta : Kind::theta_dot, j);
    return true;
  }
  if (suffix("cell.", rest)) {
    const std::size_t c = model.cell_index(rest);
    if (c == RobotModel::npos) return false;
    out = SignalRef(Kind::cell, c);
    return true;
  }
  if (suffix("foot.", rest)) {
    const auto dot = rest.rfind('.');
    if (dot == std::string::npos) return false;
    const std::size_t f = model.foot_index(rest.substr(0, dot));
    const std::string field = rest.substr(dot + 1);
    if (f == RobotModel::npos) return false;
    if (field == "force") out = SignalRef(Kind::foot_force, f);
    else if (field == "cop") out = SignalRef(Kind::foot_cop, f);
    else if (field == "height") out = SignalRef(Kind::foot_height, f);
    else if (field == "loaded") out = SignalRef(Kind::foot_loaded, f);
    else return false;
    return true;
  }
  return false;
}

std::vector<std::string> SignalRef::all_names(const RobotModel& model) {
  std::vector<std::string> n = {"cop", "cop_valid", "cop_static", "phi", "phi_dot", "com_x", "com_y", "force_total"};
  for (const auto& j : model.joints()) {
    n.push_back("theta." + j.name);
    n.push_back("theta_dot." + j.name);
  }
  for (const auto& c : model.load_cells()) n.push_back("cell." + c.name);
  for (const auto& f : model.feet())
    for (const char* field : {"force", "cop", "height", "loaded"}) n.push_back("foot." + f.name + "." + field);
  return n;
}

}  // namespace zmpctl
