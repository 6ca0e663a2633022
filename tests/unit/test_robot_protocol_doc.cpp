// docs/robot_protocol.md is what a robot vendor implements from, so its numbers are checked
// against the encoder here: the test reads the document's text (the byte-layout tables, the
// size formulas in the section titles, the table of frame sizes of the shipped robots) and
// compares with what wire::encode writes and with the shipped robot files.
#include <doctest/doctest.h>

#include <fstream>
#include <map>
// GCC 12 at -O1 (the sanitizer job) warns inside std::regex's own code (-Wmaybe-uninitialized on
// a std::function member of its NFA states, a known false positive); -Werror would stop the build.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "zmpctl/robot/protocol.hpp"

using namespace zmpctl::wire;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  REQUIRE_MESSAGE(in.good(), "cannot read " << path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string doc() { return read_text(std::string(ZMPCTL_SOURCE_DIR) + "/docs/robot_protocol.md"); }

/// The lines of the section whose title starts with @p title (up to the next "## ").
std::vector<std::string> section(const std::string& text, const std::string& title) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) {
      if (inside) break;
      inside = line.rfind("## " + title, 0) == 0;
      if (inside) out.push_back(line);
      continue;
    }
    if (inside) out.push_back(line);
  }
  return out;
}

/// Cells of a markdown table row "| a | b |" (trimmed); empty if not a row.
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  if (line.empty() || line[0] != '|') return out;
  std::string cell;
  for (std::size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '|') {
      const auto b = cell.find_first_not_of(' '), e = cell.find_last_not_of(' ');
      out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
      cell.clear();
    } else {
      cell += line[i];
    }
  }
  return out;
}

bool is_integer(const std::string& s) { return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos; }

/// The fixed-size header rows of a layout table (numeric offset and size): offset → size.
std::map<std::size_t, std::size_t> header_rows(const std::vector<std::string>& lines) {
  std::map<std::size_t, std::size_t> rows;
  for (const auto& l : lines) {
    const auto c = cells(l);
    if (c.size() == 4 && is_integer(c[0]) && is_integer(c[1])) rows[std::stoul(c[0])] = std::stoul(c[1]);
  }
  return rows;
}

/// Checks that the header rows tile [0, end) without gap or overlap; returns end.
std::size_t tiled_end(const std::map<std::size_t, std::size_t>& rows) {
  std::size_t at = 0;
  for (const auto& [offset, size] : rows) {
    CAPTURE(offset);
    CHECK(offset == at);
    at = offset + size;
  }
  return at;
}

std::size_t encoded_sensor_bytes(std::size_t joints, std::size_t cells) {
  SensorMessage m;
  m.joints = static_cast<std::uint8_t>(joints);
  m.cells = static_cast<std::uint8_t>(cells);
  std::array<std::uint8_t, kMaxDatagramBytes> buf{};
  return encode(m, buf);
}

std::size_t encoded_command_bytes(std::size_t joints) {
  CommandMessage c;
  c.joints = static_cast<std::uint8_t>(joints);
  std::array<std::uint8_t, kMaxDatagramBytes> buf{};
  return encode(c, buf);
}

}  // namespace

TEST_CASE("protocol doc: the sensor frame's layout table and size formula are the encoder's") {
  const auto lines = section(doc(), "Sensor frame");
  REQUIRE(!lines.empty());
  std::smatch m;
  REQUIRE(std::regex_search(lines[0], m, std::regex(R"((\d+) \+ 16·J \+ 8·C \+ (\d+) bytes)")));
  CHECK(std::stoul(m[1]) == kSensorHeaderBytes);
  CHECK(std::stoul(m[2]) == kCrcBytes);
  // The per-joint and per-cell coefficients, from the encoder.
  CHECK(encoded_sensor_bytes(1, 0) - encoded_sensor_bytes(0, 0) == 16);
  CHECK(encoded_sensor_bytes(0, 1) - encoded_sensor_bytes(0, 0) == 8);
  CHECK(encoded_sensor_bytes(0, 0) == kSensorHeaderBytes + kCrcBytes);
  // The header rows of the table end where the angles start.
  CHECK(tiled_end(header_rows(lines)) == kSensorHeaderBytes);
  bool version_row = false;
  for (const auto& l : lines) {
    const auto c = cells(l);
    if (c.size() == 4 && c[0] == "4" && c[3].find("protocol version = ") != std::string::npos) {
      version_row = true;
      CHECK(c[3] == "protocol version = " + std::to_string(kProtocolVersion));
    }
  }
  CHECK(version_row);
}

TEST_CASE("protocol doc: the command frame's layout table and size formula are the encoder's") {
  const auto lines = section(doc(), "Command frame");
  REQUIRE(!lines.empty());
  std::smatch m;
  REQUIRE(std::regex_search(lines[0], m, std::regex(R"((\d+) \+ 8·J \+ (\d+) bytes)")));
  CHECK(std::stoul(m[1]) == kCommandHeaderBytes);
  CHECK(std::stoul(m[2]) == kCrcBytes);
  CHECK(encoded_command_bytes(1) - encoded_command_bytes(0) == 8);
  CHECK(encoded_command_bytes(0) == kCommandHeaderBytes + kCrcBytes);
  const auto rows = header_rows(lines);
  CHECK(tiled_end(rows) == kCommandHeaderBytes);
  // The fields the encoder writes at those offsets: flags at 16 (4 bytes), damping at 20 (8).
  CommandMessage c;
  c.joints = 0;
  c.flags = kCommandAckValid;
  c.safe_damping_nms = 0.25;
  std::array<std::uint8_t, kMaxDatagramBytes> buf{};
  REQUIRE(encode(c, buf) > 0);
  REQUIRE(rows.count(16) == 1);
  REQUIRE(rows.count(20) == 1);
  CHECK(rows.at(16) == 4);
  CHECK(rows.at(20) == 8);
  CHECK(get_u32(buf.data() + 16) == kCommandAckValid);
  CHECK(get_f64(buf.data() + 20) == 0.25);
}

TEST_CASE("protocol doc: the frame sizes of the shipped robots equal the encoded sizes") {
  const auto lines = section(doc(), "Frame sizes of the shipped robots");
  REQUIRE(!lines.empty());
  int checked = 0;
  for (const auto& l : lines) {
    const auto c = cells(l);
    if (c.size() != 5 || !is_integer(c[1])) continue;
    CAPTURE(l);
    const std::size_t nj = std::stoul(c[1]), nc = std::stoul(c[2]);
    CHECK(std::stoul(c[3]) == encoded_sensor_bytes(nj, nc));
    CHECK(std::stoul(c[3]) == sensor_frame_bytes(nj, nc));
    CHECK(std::stoul(c[4]) == encoded_command_bytes(nj));
    CHECK(std::stoul(c[4]) == command_frame_bytes(nj));
    // J and C are those of the robot the named scenario uses.
    std::smatch m;
    REQUIRE(std::regex_search(c[0], m, std::regex(R"(`([a-z_]+\.json)`)")));
    const std::string dir = std::string(ZMPCTL_SOURCE_DIR) + "/configs/scenarios/";
    const auto scenario = nlohmann::json::parse(read_text(dir + m[1].str()));
    const auto robot = nlohmann::json::parse(read_text(dir + scenario.at("robot").get<std::string>()));
    CHECK(robot.at("joints").size() == nj);
    CHECK(robot.at("load_cells").size() == nc);
    ++checked;
  }
  CHECK(checked == 2);
}

TEST_CASE("protocol doc: the signs of angles and torques are stated in the document itself") {
  const auto lines = section(doc(), "Frames and signs");
  REQUIRE(lines.size() > 5);
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  // The single link: θ toward the toe, τ in +θ; the biped: inward-positive tilts, interior hip
  // angles, conjugate torques (docs/model.md §2.2, docs/conventions.md).
  CHECK(text.find("positive toward the toe") != std::string::npos);
  CHECK(text.find("positive in +θ") != std::string::npos);
  CHECK(text.find("positive when the hip moves") != std::string::npos);
  CHECK(text.find("interior angles") != std::string::npos);
  CHECK(text.find("conjugate to θ_i") != std::string::npos);
}
