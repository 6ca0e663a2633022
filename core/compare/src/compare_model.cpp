// The model check of `zmpctl compare`: every backend must have built the same robot
// (summary.json / describe backend.model) before their trajectories mean anything.
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "zmpctl/compare/compare.hpp"

namespace zmpctl::compare {

namespace {

double number(const nlohmann::json& j) { return j.is_number() ? j.get<double>() : NAN; }

void check(std::vector<ModelDifference>& out, const std::string& q, double a, double b, double tol) {
  if (!(std::abs(b - a) <= tol)) out.push_back({q, a, b, b - a, ""});
}

void check_vec(std::vector<ModelDifference>& out, const std::string& q, const nlohmann::json& a,
               const nlohmann::json& b, double tol) {
  for (std::size_t k = 0; k < 2; ++k) {
    const double va = a.is_array() && a.size() > k ? number(a[k]) : NAN;
    const double vb = b.is_array() && b.size() > k ? number(b[k]) : NAN;
    check(out, q + (k == 0 ? ".x" : ".y"), va, vb, tol);
  }
}

std::map<std::string, nlohmann::json> by_name(const nlohmann::json& list) {
  std::map<std::string, nlohmann::json> m;
  if (!list.is_array()) return m;
  for (const auto& e : list)
    if (e.is_object() && e.contains("name")) m[e["name"].get<std::string>()] = e;
  return m;
}

void check_list(std::vector<ModelDifference>& out, const std::string& what, const nlohmann::json& a,
                const nlohmann::json& b, double tol, const std::vector<const char*>& scalars, const char* vec) {
  const auto ma = by_name(a), mb = by_name(b);
  for (const auto& [name, ea] : ma) {
    const std::string q = what + "[" + name + "]";
    auto it = mb.find(name);
    if (it == mb.end()) {
      out.push_back({q, NAN, NAN, NAN, "missing in B"});
      continue;
    }
    const auto& eb = it->second;
    for (const char* s : scalars)
      check(out, q + "." + s, ea.contains(s) ? number(ea[s]) : NAN, eb.contains(s) ? number(eb[s]) : NAN, tol);
    check_vec(out, q + "." + vec, ea.value(vec, nlohmann::json()), eb.value(vec, nlohmann::json()), tol);
  }
  for (const auto& [name, eb] : mb)
    if (!ma.count(name)) out.push_back({what + "[" + name + "]", NAN, NAN, NAN, "missing in A"});
}

std::string fmt(double v) {
  if (std::isnan(v)) return "—";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

}  // namespace

std::vector<ModelDifference> compare_models(const nlohmann::json& a, const nlohmann::json& b, double tol) {
  std::vector<ModelDifference> out;
  check(out, "total_mass_kg", number(a.value("total_mass_kg", nlohmann::json())),
        number(b.value("total_mass_kg", nlohmann::json())), tol);
  check_vec(out, "com_m", a.value("com_m", nlohmann::json()), b.value("com_m", nlohmann::json()), tol);
  check_list(out, "links", a.value("links", nlohmann::json()), b.value("links", nlohmann::json()), tol,
             {"mass_kg", "inertia_kgm2"}, "com_m");
  check_list(out, "contact_points", a.value("contact_points", nlohmann::json()),
             b.value("contact_points", nlohmann::json()), tol, {}, "position_m");
  return out;
}

std::string model_difference_table(const std::string& name_a, const std::string& name_b,
                                   const std::vector<ModelDifference>& diffs) {
  std::ostringstream o;
  o << "| quantity | " << name_a << " | " << name_b << " | difference (" << name_b << " − " << name_a << ") |\n"
    << "|---|---|---|---|\n";
  for (const auto& d : diffs)
    o << "| " << d.quantity << " | " << fmt(d.a) << " | " << fmt(d.b) << " | "
      << (d.note == "missing in A"   ? "missing in " + name_a
          : d.note == "missing in B" ? "missing in " + name_b
                                     : fmt(d.diff))
      << " |\n";
  return o.str();
}

}  // namespace zmpctl::compare
