// Writes seed frames for the fuzzer into the directory given as argv[1].
#include <cstdio>
#include <string>

#include "zmpctl/robot/protocol.hpp"

using namespace zmpctl::wire;

namespace {
void write(const std::string& path, const std::uint8_t* p, std::size_t n) {
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(p, 1, n, f);
    std::fclose(f);
  }
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const std::string dir = argv[1];
  std::uint8_t buf[kMaxDatagramBytes];
  SensorMessage s;
  s.sequence = 7;
  s.timestamp_us = 123456;
  s.joints = 5;
  s.cells = 4;
  for (int j = 0; j < 5; ++j) s.angle_rad[static_cast<std::size_t>(j)] = 0.1 * j;
  for (int k = 0; k < 4; ++k) s.cell_raw[static_cast<std::size_t>(k)] = 10.0 + k;
  write(dir + "/sensor_5x4", buf, encode(s, buf));
  s.joints = 1;
  s.cells = 2;
  write(dir + "/sensor_1x2", buf, encode(s, buf));
  CommandMessage c;
  c.mode = CommandMode::torque;
  c.joints = 5;
  c.torque_nm[0] = 1.5;
  write(dir + "/command_5", buf, encode(c, buf));
  return 0;
}
