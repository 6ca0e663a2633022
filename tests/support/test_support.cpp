#include "test_support.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace zmpctl::test {

RobotModel actuated_pendulum(double mass_kg, double dist_m, double inertia_com_kgm2, nlohmann::json actuator,
                             const std::string& source) {
  nlohmann::json doc = nlohmann::json::parse(R"({
    "name": "actuated_pendulum",
    "links": [
      {"name": "foot", "mass_kg": 0.05, "inertia_kgm2": 1.6667e-4, "com_m": [0.0, 0.0]},
      {"name": "bob", "mass_kg": 1.0, "inertia_kgm2": 0.1, "com_m": [0.0, -0.2]}
    ],
    "joints": [
      {"name": "pivot", "parent": "foot", "child": "bob", "anchor_m": [0.0, 0.0], "angle_sign": -1}
    ],
    "load_cells": [
      {"name": "toe", "link": "foot", "position_m": [0.1, 0.0]},
      {"name": "heel", "link": "foot", "position_m": [-0.1, 0.0]}
    ],
    "feet": [{"name": "foot", "link": "foot", "inner_cell": "toe", "outer_cell": "heel"}]
  })");
  doc["links"][1]["mass_kg"] = mass_kg;
  doc["links"][1]["inertia_kgm2"] = inertia_com_kgm2;
  doc["links"][1]["com_m"] = {0.0, -dist_m};
  doc["joints"][0]["actuator"] = actuator.is_null() ? nlohmann::json::object() : std::move(actuator);
  return RobotModel::from_json(doc, source);
}

void skip_case(const std::string& why) {
  std::printf("zmpctl-skip: %s\n", why.c_str());
  std::fflush(stdout);
}

std::filesystem::path source_path(const std::string& relative) {
  return std::filesystem::path(ZMPCTL_SOURCE_DIR) / relative;
}

std::filesystem::path binary_path(const std::string& relative) {
  return std::filesystem::path(ZMPCTL_BINARY_DIR) / relative;
}

const PluginRegistry& registry() {
  static const PluginRegistry r({binary_path("lib/zmpctl")});
  return r;
}

std::filesystem::path temp_dir(const std::string& name) {
  auto dir = binary_path("test-output") / (name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

int run_command(const std::string& command, std::string* output) {
  std::string full = command + " 2>&1";
  FILE* pipe = ::popen(full.c_str(), "r");
  if (!pipe) return -1;
  std::array<char, 4096> buf{};
  std::string out;
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  int status = ::pclose(pipe);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

namespace {
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}
}  // namespace

const std::string& ReferenceRow::text(const std::string& column) const {
  const auto it = fields.find(column);
  if (it == fields.end()) throw std::runtime_error("reference row has no column '" + column + "'");
  return it->second;
}

double ReferenceRow::num(const std::string& column) const {
  const std::string& t = text(column);
  std::size_t used = 0;
  const double v = std::stod(t, &used);
  if (used != t.size()) throw std::runtime_error("reference column '" + column + "': not a number: " + t);
  return v;
}

std::vector<ReferenceRow> read_reference(const std::string& name) {
  const auto file = source_path("tests/data/reference/" + name);
  std::ifstream in(file);
  if (!in)
    throw std::runtime_error(file.string() + ": missing; regenerate it with tools/reference/ (docs/conventions.md)");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(file.string() + ": empty");
  const auto header = split_csv(line);
  std::vector<ReferenceRow> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto cells = split_csv(line);
    if (cells.size() != header.size())
      throw std::runtime_error(file.string() + ": row " + std::to_string(rows.size() + 2) + " has " +
                               std::to_string(cells.size()) + " cells, the header " + std::to_string(header.size()));
    ReferenceRow r;
    for (std::size_t i = 0; i < header.size(); ++i) r.fields[header[i]] = cells[i];
    rows.push_back(std::move(r));
  }
  if (rows.empty()) throw std::runtime_error(file.string() + ": no rows");
  return rows;
}

int free_udp_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return -1;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  socklen_t len = sizeof(addr);
  int port = -1;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0)
    port = ntohs(addr.sin_port);
  ::close(fd);
  return port;
}

int run_argv(const std::vector<std::string>& argv, std::string* output) {
  int fds[2];
  if (::pipe(fds) != 0) return -1;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[1], 1);
  posix_spawn_file_actions_adddup2(&fa, fds[1], 2);
  posix_spawn_file_actions_addclose(&fa, fds[0]);
  std::vector<std::string> copy = argv;
  std::vector<char*> args;
  for (auto& a : copy) args.push_back(a.data());
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, copy.front().c_str(), &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(fds[1]);
  std::string out;
  std::array<char, 4096> buf{};
  ssize_t n;
  while ((n = ::read(fds[0], buf.data(), buf.size())) > 0) out.append(buf.data(), static_cast<std::size_t>(n));
  ::close(fds[0]);
  if (rc != 0) return -1;
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string scenario_path(const std::string& name) { return source_path("configs/scenarios/" + name).string(); }

std::string zmpctl_bin() {
  const char* b = std::getenv("ZMPCTL_BIN");
  return b ? b : binary_path("bin/zmpctl").string();
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_text(const std::filesystem::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error("cannot open " + p.string());
  return nlohmann::json::parse(in);
}

std::size_t NumericCsv::col(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  throw std::runtime_error("no column " + name);
}

bool NumericCsv::has(const std::string& name) const {
  for (const auto& h : header)
    if (h == name) return true;
  return false;
}

NumericCsv read_numeric_csv(const std::filesystem::path& p) {
  NumericCsv csv;
  std::ifstream in(p);
  std::string line, c;
  std::getline(in, line);
  std::stringstream hs(line);
  while (std::getline(hs, c, ',')) csv.header.push_back(c);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    while (std::getline(ss, c, ',')) row.push_back(std::strtod(c.c_str(), nullptr));
    csv.rows.push_back(row);
  }
  return csv;
}

}  // namespace zmpctl::test
