#include "robot_params.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

#include "zmpctl/plugin_params.hpp"
#include "zmpctl/robot/protocol.hpp"

namespace zmpctl::robot {

const char* const kParamsSchema = R"json({
  "$schema": "http://json-schema.org/draft-07/schema#",
  "title": "robot backend parameters",
  "type": "object",
  "additionalProperties": false,
  "properties": {
    "address": {"type": "string", "maxLength": 255, "default": "127.0.0.1:47001",
                "description": "HOST:PORT of the robot's I/O computer (or of `zmpctl emulate --listen`)"},
    "bind": {"type": "string", "maxLength": 255, "default": "0.0.0.0:0",
             "description": "local HOST:PORT of this host (port 0: any free port)"},
    "watchdog_s": {"type": "number", "exclusiveMinimum": 0, "maximum": 1, "default": 0.02,
                   "description": "no valid sensor frame for this long: safe mode and a run-time fault"},
    "dry_read_frames": {"type": "integer", "minimum": 1, "maximum": 100000, "default": 50,
                        "description": "plausible sensor frames required at start-up, before any torque"},
    "dry_read_timeout_s": {"type": "number", "exclusiveMinimum": 0, "maximum": 60, "default": 2.0,
                           "description": "time allowed to collect them"},
    "initial_tolerance_rad": {"type": "number", "exclusiveMinimum": 0, "maximum": 6.3, "default": 0.3,
                              "description": "allowed |theta - initial theta| per joint at start-up"},
    "max_joint_speed_radps": {"type": "number", "exclusiveMinimum": 0, "maximum": 10000, "default": 50.0,
                              "description": "plausible encoder speed at start-up"},
    "load_cell_max_n": {"type": "number", "minimum": 0, "maximum": 1000000, "default": 0.0,
                        "description": "plausible |F| of one load cell in N; 0: 4 m g"},
    "weight_tolerance": {"type": "number", "exclusiveMinimum": 0, "maximum": 1, "default": 0.5,
                         "description": "start-up: |sum of cell forces - m g cos(slope)| <= tolerance * m g"},
    "safe_repeats": {"type": "integer", "minimum": 1, "maximum": 100, "default": 3,
                     "description": "safe commands sent at shutdown or on a fault"},
    "calibration": {
      "type": "object", "additionalProperties": false, "default": {},
      "description": "raw readings to SI: theta = direction (raw - zero_rad), F = scale_n_per_unit (raw - zero)",
      "properties": {
        "encoders": {"type": "object", "default": {},
          "description": "per joint name: direction (1 or -1) and zero_rad (raw reading at theta = 0)",
          "additionalProperties": {"type": "object", "additionalProperties": false,
            "properties": {"direction": {"enum": [-1, 1], "default": 1}, "zero_rad": {"type": "number", "default": 0}}}},
        "load_cells": {"type": "object", "default": {},
          "description": "per load-cell name: scale_n_per_unit and zero (raw reading at no load)",
          "additionalProperties": {"type": "object", "additionalProperties": false,
            "properties": {"scale_n_per_unit": {"type": "number", "default": 1}, "zero": {"type": "number", "default": 0}}}}
      }
    },
    "torque_limit_nm": {"type": "object", "default": {},
      "description": "|tau| limit per joint enforced on every command (default: the model's torque_limit_nm)",
      "additionalProperties": {"type": "number", "exclusiveMinimum": 0}},
    "joint_limits_rad": {"type": "object", "default": {},
      "description": "[min, max] of theta per joint; outside: safe mode (default: the model's angle_limits_rad)",
      "additionalProperties": {"type": "array", "minItems": 2, "maxItems": 2, "items": {"type": "number"}}}
  }
})json";

namespace {

std::string text(const nlohmann::json& j, const char* key, const std::string& fallback) {
  if (!j.contains(key)) return fallback;
  if (!j.at(key).is_string()) params::bad(std::string("/") + key, "bad value", "a string \"HOST:PORT\"", j.at(key));
  return j.at(key).get<std::string>();
}

int integer(const nlohmann::json& j, const char* key, int fallback, int min) {
  if (!j.contains(key)) return fallback;
  const auto& v = j.at(key);
  if (!v.is_number_integer() || v.get<long>() < min || v.get<long>() > 1000000)
    params::bad(std::string("/") + key, "bad value", "an integer >= " + std::to_string(min), v);
  return v.get<int>();
}

double finite(const nlohmann::json& v, const std::string& at) {
  if (!v.is_number() || !std::isfinite(v.get<double>())) params::bad(at, "bad value", "a finite number", v);
  return v.get<double>();
}

}  // namespace

RobotParams parse_params(const nlohmann::json& j) {
  RobotParams p;
  if (j.is_null()) return p;
  if (!j.is_object()) params::bad("", "bad value", "an object", j);
  p.address = text(j, "address", p.address);
  p.bind = text(j, "bind", p.bind);
  // Resolve now so that a bad address is bad input before anything else happens.
  for (const char* key : {"address", "bind"}) {
    try {
      (void)wire::parse_endpoint(key == std::string("address") ? p.address : p.bind);
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      const auto at = what.find(", found ");
      throw ConfigError(ConfigIssue{"", std::string("/backends/robot/") + key, "bad address",
                                    "HOST:PORT (IPv4 address or host name, port 0-65535)",
                                    at == std::string::npos ? what : what.substr(at + 8),
                                    std::string("e.g. --set backends.robot.") + key + "=127.0.0.1:47001"});
    }
  }
  p.watchdog_s = params::number(j, "watchdog_s", p.watchdog_s);
  p.dry_read_frames = integer(j, "dry_read_frames", p.dry_read_frames, 1);
  p.dry_read_timeout_s = params::number(j, "dry_read_timeout_s", p.dry_read_timeout_s);
  p.initial_tolerance_rad = params::number(j, "initial_tolerance_rad", p.initial_tolerance_rad);
  p.max_joint_speed_radps = params::number(j, "max_joint_speed_radps", p.max_joint_speed_radps);
  p.load_cell_max_n = params::number(j, "load_cell_max_n", p.load_cell_max_n);
  p.weight_tolerance = params::number(j, "weight_tolerance", p.weight_tolerance);
  p.safe_repeats = integer(j, "safe_repeats", p.safe_repeats, 1);
  if (!(p.watchdog_s > 0.0)) params::bad("/watchdog_s", "bad value", "a time > 0 in s", j.at("watchdog_s"));
  if (j.contains("calibration")) {
    const auto& c = j.at("calibration");
    if (c.contains("encoders"))
      for (auto it = c.at("encoders").begin(); it != c.at("encoders").end(); ++it) {
        EncoderCalibration e;
        const std::string at = "/calibration/encoders/" + it.key();
        if (it->contains("direction")) {
          e.direction = finite(it->at("direction"), at + "/direction");
          if (e.direction != 1.0 && e.direction != -1.0)
            params::bad(at + "/direction", "bad value", "1 or -1", it->at("direction"));
        }
        if (it->contains("zero_rad")) e.zero_rad = finite(it->at("zero_rad"), at + "/zero_rad");
        p.encoders[it.key()] = e;
      }
    if (c.contains("load_cells"))
      for (auto it = c.at("load_cells").begin(); it != c.at("load_cells").end(); ++it) {
        CellCalibration cc;
        const std::string at = "/calibration/load_cells/" + it.key();
        if (it->contains("scale_n_per_unit"))
          cc.scale_n_per_unit = finite(it->at("scale_n_per_unit"), at + "/scale_n_per_unit");
        if (it->contains("zero")) cc.zero = finite(it->at("zero"), at + "/zero");
        if (cc.scale_n_per_unit == 0.0)
          params::bad(at + "/scale_n_per_unit", "bad value", "a non-zero scale", it->at("scale_n_per_unit"));
        p.cells[it.key()] = cc;
      }
  }
  if (j.contains("torque_limit_nm"))
    for (auto it = j.at("torque_limit_nm").begin(); it != j.at("torque_limit_nm").end(); ++it) {
      const double v = finite(*it, "/torque_limit_nm/" + it.key());
      if (!(v > 0.0)) params::bad("/torque_limit_nm/" + it.key(), "bad value", "a limit > 0 in N m", *it);
      p.torque_limit_nm[it.key()] = v;
    }
  if (j.contains("joint_limits_rad"))
    for (auto it = j.at("joint_limits_rad").begin(); it != j.at("joint_limits_rad").end(); ++it) {
      const std::string at = "/joint_limits_rad/" + it.key();
      if (!it->is_array() || it->size() != 2) params::bad(at, "bad value", "[min, max] in rad", *it);
      const double lo = finite(it->at(0), at + "/0"), hi = finite(it->at(1), at + "/1");
      if (!(lo < hi)) params::bad(at, "bad value", "min < max", *it);
      p.joint_limits_rad[it.key()] = {lo, hi};
    }
  return p;
}

}  // namespace zmpctl::robot
