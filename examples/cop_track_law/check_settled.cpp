// check_settled RUN_DIR: compares the last second of a cop_track run with the closed form.
//
// At rest the ground's normal force F_n acts at the CoP P; about the ankle (at the origin, at
// ground height) the ankle torque is tau = -P F_n. The body (mass M, CoM at distance L from the
// ankle) is at rest where gravity balances that torque; with the slope as tilted gravity the
// link stands at theta = alpha when tau = 0 (paper Sec. II, eq. (1)-(3)), so in general
//     M g L sin(theta - alpha) = P_d F_n,      F_n = (M + m_foot) g cos(alpha).
// The integral term u must then hold tau - K_p (theta_d - theta), theta_d the angle at phase
// entry (the initial angle). When that exceeds u_max, u stays clamped at u_max and the rest
// state is instead where M g L sin(theta - alpha) + K_p (theta_d - theta) + u_max = 0, with the
// CoP at P = M g L sin(theta - alpha) / F_n: the saturated case has its closed form too.
// Everything here comes from the resolved config (robot file, slope, the reference's target,
// the gains): nothing from the law under test.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: check_settled RUN_DIR\n";
    return 2;
  }
  const std::string dir = argv[1];
  const auto config = nlohmann::json::parse(std::ifstream(dir + "/config.resolved.json"));
  double body_mass = 0, foot_mass = 0, com_distance = 0;
  for (const auto& link : config["robot"]["links"]) {
    if (link["name"] == "body") {
      body_mass = link["mass_kg"];
      com_distance = std::hypot(link["com_m"][0].get<double>(), link["com_m"][1].get<double>());
    } else {
      foot_mass += link["mass_kg"].get<double>();
    }
  }
  const double alpha = config["environment"]["slope_rad"];
  const double p_d = config["phases"]["track"]["laws"]["ankle"]["references"]["cop"]["params"]["segments"].back()["to"];
  const double g = config["environment"].value("gravity_mps2", 9.81);
  const auto& law = config["phases"]["track"]["laws"]["ankle"]["params"];
  const double kp = law["kp"], u_max = law["u_max_nm"];
  const double theta_d = config["initial"]["joint_angles_rad"]["ankle"];
  const double mgl = body_mass * g * com_distance;  // A L
  const double f_n = (body_mass + foot_mass) * g * std::cos(alpha);
  double theta_expected = alpha + std::asin(p_d * f_n / mgl);
  double cop_expected = p_d;
  const double u_needed = -p_d * f_n - kp * (theta_d - theta_expected);
  if (std::abs(u_needed) > u_max) {
    const double u = std::copysign(u_max, u_needed);
    double th = theta_expected;
    for (int i = 0; i < 50; ++i)  // Newton on mgl sin(th - alpha) + kp (theta_d - th) + u = 0
      th -= (mgl * std::sin(th - alpha) + kp * (theta_d - th) + u) / (mgl * std::cos(th - alpha) - kp);
    theta_expected = th;
    cop_expected = mgl * std::sin(th - alpha) / f_n;
    std::printf("integral term saturated (needs %.3f N m, u_max %.3f N m)\n", u_needed, u_max);
  }

  // Mean of q.ankle and cop over the last second of the log.
  std::ifstream log(dir + "/log.csv");
  std::string line;
  std::getline(log, line);
  std::vector<std::string> header;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) header.push_back(line);
  auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    std::cerr << "log.csv has no column " << name << '\n';
    std::exit(2);
  };
  const std::size_t it = column("t"), iq = column("q.ankle"), ip = column("cop");
  std::vector<std::vector<double>> rows;
  while (std::getline(log, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) row.push_back(std::strtod(cell.c_str(), nullptr));
    rows.push_back(row);
  }
  const double t_end = rows.back()[it];
  double q = 0, p = 0;
  int n = 0;
  for (const auto& r : rows)
    if (r[it] >= t_end - 1.0) q += r[iq], p += r[ip], ++n;
  q /= n;
  p /= n;
  std::printf("theta: %.6f rad, closed form %.6f rad (difference %.2e)\n", q, theta_expected, q - theta_expected);
  std::printf("CoP:   %.6f m,   closed form %.6f m   (difference %.2e)\n", p, cop_expected, p - cop_expected);
  // Bounds: 1 mrad on the angle and 0.5 mm on the CoP (one load cell's noise-free resolution
  // is far finer; the bound covers the slow pole's remaining decay after 20 s).
  const bool ok = std::abs(q - theta_expected) < 1e-3 && std::abs(p - cop_expected) < 5e-4;
  std::puts(ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}
