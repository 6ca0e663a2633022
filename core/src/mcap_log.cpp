#include "mcap_log.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace zmpctl {

namespace {

constexpr std::size_t npos = static_cast<std::size_t>(-1);

// A JSON text written into a caller's buffer; never past its end (the buffer is sized by
// max_message_bytes(), so a cut never happens in practice, and a cut message is still bounded).
struct Json {
  char* p;
  char* end;
  void lit(const char* s) noexcept {
    const std::size_t n = std::strlen(s);
    if (static_cast<std::size_t>(end - p) < n) return;
    std::memcpy(p, s, n);
    p += n;
  }
  void text(const std::string& s) noexcept {
    if (static_cast<std::size_t>(end - p) < 2 * s.size() + 2) return;
    *p++ = '"';
    for (char c : s) {
      if (c == '"' || c == '\\') *p++ = '\\';
      *p++ = static_cast<unsigned char>(c) < 0x20 ? ' ' : c;
    }
    *p++ = '"';
  }
  // As log.csv prints it ("%.10g"); NaN and infinities, which JSON has not, as null.
  void num(double v) noexcept {
    if (!std::isfinite(v)) return lit("null");
    if (v == 0.0 && std::signbit(v)) return lit("-0.0");  // "-0" would read back as the integer 0
    if (end - p < 26) return;
    p += std::snprintf(p, 26, "%.10g", v);
  }
  // Exactly (the transforms: "%.17g" reads back bit for bit).
  void exact(double v) noexcept {
    if (!std::isfinite(v)) return lit("null");
    if (end - p < 26) return;
    p += std::snprintf(p, 26, "%.17g", v);
  }
  void uint(std::uint64_t v) noexcept {
    if (end - p < 22) return;
    p += std::snprintf(p, 22, "%llu", static_cast<unsigned long long>(v));
  }
  void key(const char* k) noexcept {
    lit("\"");
    lit(k);
    lit("\":");
  }
};

void stamp(Json& j, std::uint64_t ns) noexcept {
  j.lit("{\"sec\":");
  j.uint(ns / 1000000000u);
  j.lit(",\"nsec\":");
  j.uint(ns % 1000000000u);
  j.lit("}");
}

// The lateral plane (x to the right, y up) drawn in Foxglove's 3-D world (z up): plane x → X,
// plane y → Z; a plane rotation by a (x toward y) is a rotation by −a about Y.
void vec3(Json& j, double x, double y) noexcept {
  j.lit("{\"x\":");
  j.exact(x);
  j.lit(",\"y\":0,\"z\":");
  j.exact(y);
  j.lit("}");
}
void quat(Json& j, double angle_rad) noexcept {
  j.lit("{\"x\":0,\"y\":");
  j.exact(std::sin(-0.5 * angle_rad));
  j.lit(",\"z\":0,\"w\":");
  j.exact(std::cos(-0.5 * angle_rad));
  j.lit("}");
}

const std::string kObject = R"({"type":"object","properties":{)";

std::string number_map(const char* key, const std::vector<std::string>& names) {
  std::string s = std::string("\"") + key + R"(":{"type":"object","properties":{)";
  for (std::size_t i = 0; i < names.size(); ++i)
    s += (i ? "," : "") + ("\"" + names[i] + "\"") + R"(:{"type":["number","null"]})";
  return s + "}}";
}

// Foxglove's schemas (foxglove.FrameTransforms, foxglove.SceneUpdate), the parts zmpctl writes.
const char* kTime = R"({"type":"object","properties":{"sec":{"type":"integer"},"nsec":{"type":"integer"}}})";
const char* kVec3 =
    R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}})";
const char* kQuat =
    R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}})";
const char* kColor =
    R"({"type":"object","properties":{"r":{"type":"number"},"g":{"type":"number"},"b":{"type":"number"},"a":{"type":"number"}}})";

std::string frame_transforms_schema() {
  const std::string tf = std::string(R"({"type":"object","properties":{"timestamp":)") + kTime +
                         R"(,"parent_frame_id":{"type":"string"},"child_frame_id":{"type":"string"},"translation":)" +
                         kVec3 + R"(,"rotation":)" + kQuat + "}}";
  return R"({"title":"foxglove.FrameTransforms","type":"object","properties":{"transforms":{"type":"array","items":)" +
         tf + "}}}";
}

std::string scene_update_schema() {
  const std::string pose =
      std::string(R"({"type":"object","properties":{"position":)") + kVec3 + R"(,"orientation":)" + kQuat + "}}";
  const std::string sphere =
      R"({"type":"object","properties":{"pose":)" + pose + R"(,"size":)" + kVec3 + R"(,"color":)" + kColor + "}}";
  const std::string line =
      R"({"type":"object","properties":{"type":{"type":"integer"},"pose":)" + pose +
      R"(,"thickness":{"type":"number"},"scale_invariant":{"type":"boolean"},"points":{"type":"array","items":)" +
      kVec3 + R"(},"color":)" + kColor +
      R"(,"colors":{"type":"array"},"indices":{"type":"array","items":{"type":"integer"}}}})";
  const std::string empty = R"({"type":"array"})";
  const std::string entity = std::string(R"({"type":"object","properties":{"timestamp":)") + kTime +
                             R"(,"frame_id":{"type":"string"},"id":{"type":"string"},"lifetime":)" + kTime +
                             R"(,"frame_locked":{"type":"boolean"},"metadata":)" + empty + R"(,"arrows":)" + empty +
                             R"(,"cubes":)" + empty + R"(,"spheres":{"type":"array","items":)" + sphere +
                             R"(},"cylinders":)" + empty + R"(,"lines":{"type":"array","items":)" + line +
                             R"(},"triangles":)" + empty + R"(,"texts":)" + empty + R"(,"models":)" + empty + "}}";
  return R"({"title":"foxglove.SceneUpdate","type":"object","properties":{"deletions":{"type":"array"},"entities":{"type":"array","items":)" +
         entity + "}}}";
}

std::vector<std::string> joint_names(const RobotModel& m) {
  std::vector<std::string> v;
  for (const auto& j : m.joints()) v.push_back(j.name);
  return v;
}
std::vector<std::string> cell_names(const RobotModel& m) {
  std::vector<std::string> v;
  for (const auto& c : m.load_cells()) v.push_back(c.name);
  return v;
}

}  // namespace

std::vector<std::string> McapLog::topics() {
  return {"/joint_states", "/cop", "/phi", "/com", "/load_cells", "/phase", "/robot_frame", "/tf", "/scene"};
}

McapLog::McapLog(const RobotModel& model, std::vector<std::string> names, std::vector<std::vector<std::string>> labels,
                 std::size_t chunk_bytes)
    : model_(model), names_(std::move(names)), labels_(std::move(labels)), writer_(chunk_bytes, 0) {
  labels_.resize(names_.size());
  t_ = col("t");
  phase_ = col("phase");
  support_ = col("support");
  cop_ = col("cop");
  cop_ref_ = col("cop_ref");
  phi_ = col("phi");
  com_x_ = col("com_x");
  force_total_ = col("force_total");
  t_robot_ = col("t_robot");
  sequence_ = col("sequence");
  flags_ = col("flags");
  for (const auto& j : model.joints()) {
    q_.push_back(col("q." + j.name));
    qd_.push_back(col("qd." + j.name));
    tau_.push_back(col("tau." + j.name));
  }
  for (const auto& c : model.load_cells()) cell_.push_back(col("f." + c.name));
  if (t_ == npos) throw std::runtime_error("an MCAP log needs a column t");
  theta_.assign(model.joints().size(), 0.0);
  writer_.set_limits(chunk_bytes, max_message_bytes());
}

std::size_t McapLog::col(const std::string& name) const {
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return i;
  return npos;
}

std::size_t McapLog::max_message_bytes() const {
  // Every column printed with its name (the joint maps), the labels, and the scene: generous.
  std::size_t n = 4096;
  for (const auto& s : names_) n += 2 * s.size() + 32;
  for (const auto& l : labels_)
    for (const auto& s : l) n = std::max(n, 4096 + 2 * s.size());
  const std::size_t links = model_.links().size();
  n = std::max(n, 1024 + links * 512);  // /tf: a transform of about 300 characters per link
  std::size_t scene = 1024;
  for (const auto& l : model_.links()) scene += 1024 + 2 * l.name.size();
  scene += (model_.joints().size() * 2 + model_.load_cells().size()) * 256;
  return std::max(n, scene);
}

void McapLog::open(const std::string& path) {
  writer_.open(path);
  auto& w = writer_;
  const std::string num = R"({"type":["number","null"]})";
  const std::string t = R"("t_s":)" + num;
  const auto joints = joint_names(model_), cells = cell_names(model_);
  ch_joints_ = w.add_channel(w.add_schema("zmpctl.JointStates", kObject + t + "," + number_map("position_rad", joints) +
                                                                    "," + number_map("velocity_radps", joints) + "," +
                                                                    number_map("effort_nm", joints) + "}}"),
                             "/joint_states");
  ch_cop_ = w.add_channel(w.add_schema("zmpctl.Cop", kObject + t + R"(,"cop_m":)" + num + R"(,"cop_ref_m":)" + num +
                                                         R"(,"support":{"type":"string"}}})"),
                          "/cop");
  ch_phi_ = w.add_channel(w.add_schema("zmpctl.SwayAngle", kObject + t + R"(,"phi_rad":)" + num + "}}"), "/phi");
  ch_com_ = w.add_channel(w.add_schema("zmpctl.CenterOfMass", kObject + t + R"(,"com_x_m":)" + num + "}}"), "/com");
  ch_cells_ = w.add_channel(w.add_schema("zmpctl.LoadCells", kObject + t + R"(,"force_total_n":)" + num + "," +
                                                                 number_map("force_n", cells) + "}}"),
                            "/load_cells");
  ch_phase_ = w.add_channel(
      w.add_schema("zmpctl.PhaseEvent", kObject + t + R"(,"phase":{"type":"string"},"index":{"type":"integer"}}})"),
      "/phase");
  if (t_robot_ != npos)
    ch_robot_ = w.add_channel(w.add_schema("zmpctl.RobotFrame", kObject + R"("t_robot_s":)" + num + R"(,"sequence":)" +
                                                                    num + R"(,"flags":)" + num + "}}"),
                              "/robot_frame");
  ch_tf_ = w.add_channel(w.add_schema("foxglove.FrameTransforms", frame_transforms_schema()), "/tf");
  ch_scene_ = w.add_channel(w.add_schema("foxglove.SceneUpdate", scene_update_schema()), "/scene");
  first_row_ = true;
  last_phase_ = -1.0;
  base_foot_ = 0;
}

void McapLog::write_row(const double* row) noexcept {
  const double t_s = row[t_];
  const std::uint64_t ns = std::isfinite(t_s) && t_s > 0.0 ? static_cast<std::uint64_t>(std::llround(t_s * 1e9)) : 0u;
  auto value = [&](std::size_t c) { return c == npos ? NAN : row[c]; };
  static const std::string unknown = "?";
  auto label = [&](std::size_t c) -> const std::string& {
    if (c == npos) return unknown;
    const double v = row[c];
    const auto& l = labels_[c];
    return v >= 0.0 && v < static_cast<double>(l.size()) ? l[static_cast<std::size_t>(v)] : unknown;
  };
  // A message: {"t_s":t, ...fields...}, built in the chunk in place.
  char* start = nullptr;
  auto begin = [&](std::uint16_t ch, bool with_t = true) {
    const mcap::MessageSlot s = writer_.begin_message(ch, ns);
    start = s.data;
    Json j{s.data, s.data + s.capacity};
    j.lit("{");
    if (with_t) {
      j.key("t_s");
      j.num(t_s);
    }
    return j;
  };
  auto end = [&](Json& j) {
    j.lit("}");
    writer_.commit(static_cast<std::size_t>(j.p - start));
  };
  auto field = [&](Json& j, const char* key, double v) {
    j.lit(",");
    j.key(key);
    j.num(v);
  };
  auto map = [&](Json& j, const char* key, const std::vector<std::size_t>& cols, bool joints) {
    j.lit(",");
    j.key(key);
    j.lit("{");
    for (std::size_t i = 0; i < cols.size(); ++i) {
      if (i) j.lit(",");
      j.text(joints ? model_.joints()[i].name : model_.load_cells()[i].name);
      j.lit(":");
      j.num(value(cols[i]));
    }
    j.lit("}");
  };

  Json j = begin(ch_joints_);
  map(j, "position_rad", q_, true);
  map(j, "velocity_radps", qd_, true);
  map(j, "effort_nm", tau_, true);
  end(j);

  j = begin(ch_cop_);
  field(j, "cop_m", value(cop_));
  field(j, "cop_ref_m", value(cop_ref_));
  j.lit(",");
  j.key("support");
  j.text(label(support_));
  end(j);

  j = begin(ch_phi_);
  field(j, "phi_rad", value(phi_));
  end(j);

  j = begin(ch_com_);
  field(j, "com_x_m", value(com_x_));
  end(j);

  j = begin(ch_cells_);
  field(j, "force_total_n", value(force_total_));
  map(j, "force_n", cell_, false);
  end(j);

  // Phase events: the first row and every change of phase.
  const double phase = value(phase_);
  if (first_row_ || phase != last_phase_) {
    j = begin(ch_phase_);
    j.lit(",");
    j.key("phase");
    j.text(label(phase_));
    j.lit(",");
    j.key("index");
    j.num(phase);
    end(j);
    last_phase_ = phase;
  }

  if (ch_robot_ != 0) {
    j = begin(ch_robot_, false);
    j.key("t_robot_s");
    j.num(value(t_robot_));
    field(j, "sequence", value(sequence_));
    field(j, "flags", value(flags_));
    end(j);
  }

  // The links' poses: the stance foot at its reference pose (see the header), the rest by
  // forward kinematics from θ = angle_sign·q + angle_offset (model.hpp).
  const auto& feet = model_.feet();
  if (!feet.empty()) {
    const std::string& support = label(support_);
    for (std::size_t f = 0; f < feet.size(); ++f) {
      if ((support == "left" && feet[f].side == Side::left) || (support == "right" && feet[f].side == Side::right))
        base_foot_ = f;
    }
  }
  const auto& joints = model_.joints();
  bool finite = true;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const double q = value(q_[i]);
    finite = finite && std::isfinite(q);
    theta_[i] = joints[i].theta_from_q(std::isfinite(q) ? q : 0.0);
  }
  const std::size_t base = feet.empty() ? model_.root_link() : feet[base_foot_].link;
  forward_kinematics(model_, base, Pose2{}, theta_, poses_);
  if (finite) {
    j = begin(ch_tf_, false);
    j.key("transforms");
    j.lit("[");
    const auto& links = model_.links();
    for (std::size_t l = 0; l < links.size(); ++l) {
      if (l) j.lit(",");
      j.lit("{");
      j.key("timestamp");
      stamp(j, ns);
      j.lit(",");
      j.key("parent_frame_id");
      j.lit("\"world\",");
      j.key("child_frame_id");
      j.text(links[l].name);
      j.lit(",");
      j.key("translation");
      vec3(j, poses_[l].position.x, poses_[l].position.y);
      j.lit(",");
      j.key("rotation");
      quat(j, poses_[l].angle_rad);
      j.lit("}");
    }
    j.lit("]");
    end(j);
  }

  if (first_row_) {
    // The scene, once, for ever (lifetime 0): every link in its own frame as line segments
    // from its CoM to its joints' anchors and its load cells, and a sphere at its CoM. Link
    // frames coincide with the world in the reference pose (kinematics.cpp), so the points
    // are the model's reference coordinates.
    j = begin(ch_scene_, false);
    j.key("deletions");
    j.lit("[],");
    j.key("entities");
    j.lit("[");
    const auto& links = model_.links();
    for (std::size_t l = 0; l < links.size(); ++l) {
      if (l) j.lit(",");
      j.lit("{");
      j.key("timestamp");
      stamp(j, ns);
      j.lit(",");
      j.key("frame_id");
      j.text(links[l].name);
      j.lit(",");
      j.key("id");
      j.text(links[l].name);
      j.lit(R"(,"lifetime":{"sec":0,"nsec":0},"frame_locked":true,"metadata":[],"arrows":[],"cubes":[],)");
      j.lit(R"("spheres":[{"pose":{"position":)");
      vec3(j, links[l].com_m.x, links[l].com_m.y);
      j.lit(R"(,"orientation":{"x":0,"y":0,"z":0,"w":1}},"size":{"x":0.03,"y":0.03,"z":0.03},)");
      j.lit(R"("color":{"r":0.9,"g":0.4,"b":0.1,"a":1}}],"cylinders":[],)");
      j.lit(R"("lines":[{"type":2,"pose":{"position":{"x":0,"y":0,"z":0},"orientation":{"x":0,"y":0,"z":0,"w":1}},)");
      j.lit(R"("thickness":0.01,"scale_invariant":false,"points":[)");
      bool any = false;
      auto segment = [&](Vec2 a) {
        if (any) j.lit(",");
        vec3(j, links[l].com_m.x, links[l].com_m.y);
        j.lit(",");
        vec3(j, a.x, a.y);
        any = true;
      };
      for (const auto& jt : joints)
        if (jt.parent == l || jt.child == l) segment(jt.anchor_m);
      for (const auto& c : model_.load_cells())
        if (c.link == l) segment(c.position_m);
      j.lit(R"(],"color":{"r":0.2,"g":0.4,"b":0.9,"a":1},"colors":[],"indices":[]}],)");
      j.lit(R"("triangles":[],"texts":[],"models":[]})");
    }
    j.lit("]");
    end(j);
  }
  first_row_ = false;
}

void McapLog::finish(const std::string& summary_json) {
  if (summary_json.empty()) writer_.finish("summary", {});
  else writer_.finish("summary", {{"json", summary_json}});
}

}  // namespace zmpctl
