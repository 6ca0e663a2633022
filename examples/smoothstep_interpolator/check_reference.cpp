// check_reference RUN_DIR Y1 T D: the logged cop_ref of a run against the smoothstep cubic
//   y = y0 + (y1 - y0)(3 s^2 - 2 s^3),  s = clamp((t - D)/T, 0, 1),
// with y0 the logged reference at t = 0 (the phase starts at the first tick). Written from the
// formula, not from the plugin.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: check_reference RUN_DIR Y1 T D\n";
    return 2;
  }
  const double y1 = std::atof(argv[2]), T = std::atof(argv[3]), D = std::atof(argv[4]);
  std::ifstream log(std::string(argv[1]) + "/log.csv");
  std::string line;
  std::getline(log, line);
  std::vector<std::string> header;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) header.push_back(line);
  const auto it = std::find(header.begin(), header.end(), "t") - header.begin();
  const auto ir = std::find(header.begin(), header.end(), "cop_ref") - header.begin();
  if (it == static_cast<long>(header.size()) || ir == static_cast<long>(header.size())) {
    std::cerr << "log.csv lacks t or cop_ref\n";
    return 2;
  }
  double y0 = NAN, worst = 0.0, t_worst = 0.0;
  int rows = 0;
  while (std::getline(log, line)) {
    std::vector<std::string> cells;
    for (std::stringstream ss(line); std::getline(ss, line, ',');) cells.push_back(line);
    const double t = std::atof(cells[it].c_str()), r = std::atof(cells[ir].c_str());
    if (std::isnan(y0)) y0 = r;
    const double s = std::clamp((t - D) / T, 0.0, 1.0);
    const double expected = y0 + (y1 - y0) * s * s * (3.0 - 2.0 * s);
    if (std::abs(r - expected) > worst) worst = std::abs(r - expected), t_worst = t;
    ++rows;
  }
  std::printf("%d rows, y0 = %.6f m, largest |cop_ref - cubic| = %.3e m at t = %.3f s\n", rows, y0, worst, t_worst);
  // One control period of time shift moves the cubic by at most 1.5 (y1 - y0)/T * dt.
  const bool ok = rows > 100 && worst < 1e-6;
  std::puts(ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}
