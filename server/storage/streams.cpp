// The recorded streams: column layouts, row mapping and named series.
#include "storage/streams.hpp"

#include <array>
#include <cmath>

namespace g2u::storage {
namespace {

using CT = ColType;
constexpr double kDegRes = 1e-4;       // angles, deg
constexpr double kRateRes = 1e-3;      // angular rates, deg/s
constexpr double kFlexRateRes = 1e-2;  // finger flex rates, deg/s (review only)
constexpr double kQuatRes = 1e-6;      // quaternion components (about 1e-4 deg)
constexpr double kUnitRes = 1e-5;      // closure 0..1
constexpr double kPosRes = 1e-4;       // m
constexpr double kVelRes = 1e-4;       // m/s

// Estimate: flags bit 0 reference_set, 1 quasi_static, 2 finger_lock, 3+i finger i present.
const std::array<ColSpec, 32> kEstimateCols = {{
    {"t_us", CT::i64},
    {"glove_t_us", CT::i64},
    {"tilt_forward_deg", CT::quantized, kDegRes},
    {"tilt_right_deg", CT::quantized, kDegRes},
    {"yaw_left_deg", CT::quantized, kDegRes},
    {"rate_x_deg_s", CT::quantized, kRateRes},
    {"rate_y_deg_s", CT::quantized, kRateRes},
    {"rate_z_deg_s", CT::quantized, kRateRes},
    {"qw", CT::quantized, kQuatRes},
    {"qx", CT::quantized, kQuatRes},
    {"qy", CT::quantized, kQuatRes},
    {"qz", CT::quantized, kQuatRes},
    {"rel_qw", CT::quantized, kQuatRes},
    {"rel_qx", CT::quantized, kQuatRes},
    {"rel_qy", CT::quantized, kQuatRes},
    {"rel_qz", CT::quantized, kQuatRes},
    {"flags", CT::i64},
    {"thumb_flex_deg", CT::quantized, kDegRes},
    {"index_flex_deg", CT::quantized, kDegRes},
    {"middle_flex_deg", CT::quantized, kDegRes},
    {"ring_flex_deg", CT::quantized, kDegRes},
    {"little_flex_deg", CT::quantized, kDegRes},
    {"thumb_closure", CT::quantized, kUnitRes},
    {"index_closure", CT::quantized, kUnitRes},
    {"middle_closure", CT::quantized, kUnitRes},
    {"ring_closure", CT::quantized, kUnitRes},
    {"little_closure", CT::quantized, kUnitRes},
    {"thumb_flex_rate_deg_s", CT::quantized, kFlexRateRes},
    {"index_flex_rate_deg_s", CT::quantized, kFlexRateRes},
    {"middle_flex_rate_deg_s", CT::quantized, kFlexRateRes},
    {"ring_flex_rate_deg_s", CT::quantized, kFlexRateRes},
    {"little_flex_rate_deg_s", CT::quantized, kFlexRateRes},
}};
constexpr std::size_t kEstFlags = 16, kEstFlex = 17, kEstClosure = 22, kEstFlexRate = 27;

// Command: every double exact (replay compares them bit for bit).
const std::array<ColSpec, 9> kCommandCols = {{
    {"t_us", CT::i64},
    {"cmd_now_offset_us", CT::i64},  // FlightCommand::now_us - t_us
    {"forward_m_s", CT::f64},
    {"right_m_s", CT::f64},
    {"down_m_s", CT::f64},
    {"yaw_rate_deg_s", CT::f64},
    {"altitude_target_m", CT::f64},
    {"gripper", CT::i64},  // GripperAction
    {"flags", CT::i64},    // bit 0 motion_enabled, 1 glove_fresh
}};

// Telemetry, in the units of the series (the exact telemetry is in the inputs).
// flags: bit 0 link_ok, 1 armed, 2 gripper_closed.
const std::array<ColSpec, 18> kTelemetryCols = {{
    {"t_us", CT::i64},
    {"north_m", CT::quantized, kPosRes},
    {"east_m", CT::quantized, kPosRes},
    {"altitude_m", CT::quantized, kPosRes},
    {"vn_m_s", CT::quantized, kVelRes},
    {"ve_m_s", CT::quantized, kVelRes},
    {"vd_m_s", CT::quantized, kVelRes},
    {"ground_speed_m_s", CT::quantized, kVelRes},
    {"roll_deg", CT::quantized, kDegRes},
    {"pitch_deg", CT::quantized, kDegRes},
    {"yaw_deg", CT::quantized, kDegRes},
    {"battery_v", CT::quantized, 1e-3},
    {"battery_pct", CT::quantized, 1e-2},
    {"flags", CT::i64},
    {"landed", CT::i64},
    {"mode", CT::text},
    {"vel_forward_m_s", CT::quantized, kVelRes},  // body frame (rotated by yaw)
    {"vel_right_m_s", CT::quantized, kVelRes},
}};

const std::array<ColSpec, 6> kHapticCols = {{
    {"t_us", CT::i64},
    {"level", CT::i64},
    {"intensity", CT::f64},
    {"pattern", CT::i64},
    {"period_ms", CT::i64},
    {"ttl_ms", CT::i64},
}};

std::vector<SeriesSpec> build_series() {
  std::vector<SeriesSpec> s = {
      {"hand.tilt_forward_deg", Stream::estimate, 2}, {"hand.tilt_right_deg", Stream::estimate, 3},
      {"hand.yaw_left_deg", Stream::estimate, 4},     {"hand.rate_x_deg_s", Stream::estimate, 5},
      {"hand.rate_y_deg_s", Stream::estimate, 6},     {"hand.rate_z_deg_s", Stream::estimate, 7},
  };
  for (int f = 0; f < kFingerCount; ++f) {
    const std::string n = kImuNames[static_cast<std::size_t>(f + 1)];
    s.push_back({"finger." + n + ".flex_deg", Stream::estimate, kEstFlex + static_cast<std::size_t>(f),
                 static_cast<int>(kEstFlags), 3 + f});
    s.push_back({"finger." + n + ".closure", Stream::estimate, kEstClosure + static_cast<std::size_t>(f),
                 static_cast<int>(kEstFlags), 3 + f});
  }
  const std::vector<SeriesSpec> rest = {
      {"cmd.forward_m_s", Stream::command, 2},
      {"cmd.right_m_s", Stream::command, 3},
      {"cmd.down_m_s", Stream::command, 4},
      {"cmd.yaw_rate_deg_s", Stream::command, 5},
      {"cmd.altitude_target_m", Stream::command, 6},
      {"uav.north_m", Stream::telemetry, 1},
      {"uav.east_m", Stream::telemetry, 2},
      {"uav.altitude_m", Stream::telemetry, 3},
      {"uav.vn_m_s", Stream::telemetry, 4},
      {"uav.ve_m_s", Stream::telemetry, 5},
      {"uav.vd_m_s", Stream::telemetry, 6},
      {"uav.ground_speed_m_s", Stream::telemetry, 7},
      {"uav.roll_deg", Stream::telemetry, 8},
      {"uav.pitch_deg", Stream::telemetry, 9},
      {"uav.yaw_deg", Stream::telemetry, 10},
      {"uav.battery_v", Stream::telemetry, 11},
      {"haptic.level", Stream::haptic, 1},
      {"haptic.intensity", Stream::haptic, 2},
      // The dashboard's names (docs/api.md, "Sessions": the series names): aliases and body-frame speeds.
      {"command.forward_m_s", Stream::command, 2},
      {"command.right_m_s", Stream::command, 3},
      {"uav.pos_n_m", Stream::telemetry, 1},
      {"uav.pos_e_m", Stream::telemetry, 2},
      {"uav.pos_d_m", Stream::telemetry, 3, -1, 0, -1.0},
      {"uav.vel_forward_m_s", Stream::telemetry, 16},
      {"uav.vel_right_m_s", Stream::telemetry, 17},
  };
  s.insert(s.end(), rest.begin(), rest.end());
  return s;
}

}  // namespace

const char* to_string(Stream s) {
  switch (s) {
    case Stream::inputs:
      return "inputs";
    case Stream::estimate:
      return "estimates";
    case Stream::command:
      return "commands";
    case Stream::telemetry:
      return "telemetry";
    case Stream::haptic:
      return "haptics";
  }
  return "unknown";
}

std::optional<Stream> stream_from_string(std::string_view s) {
  for (int i = 0; i <= kNumericStreams; ++i) {
    if (s == to_string(static_cast<Stream>(i))) return static_cast<Stream>(i);
  }
  return std::nullopt;
}

std::span<const ColSpec> columns_of(Stream s) {
  switch (s) {
    case Stream::estimate:
      return kEstimateCols;
    case Stream::command:
      return kCommandCols;
    case Stream::telemetry:
      return kTelemetryCols;
    case Stream::haptic:
      return kHapticCols;
    case Stream::inputs:
      break;
  }
  return {};
}

void encode_estimate(ColumnEncoder& e, TimeUs now_us, const HandPose& p) {
  e.set_i64(0, now_us);
  e.set_i64(1, static_cast<std::int64_t>(p.t_us));
  e.set_f64(2, p.tilt_forward_deg);
  e.set_f64(3, p.tilt_right_deg);
  e.set_f64(4, p.yaw_left_deg);
  e.set_f64(5, p.wrist_rate_deg_s.x);
  e.set_f64(6, p.wrist_rate_deg_s.y);
  e.set_f64(7, p.wrist_rate_deg_s.z);
  const Quat q[2] = {p.wrist_q, p.wrist_rel_q};
  for (std::size_t k = 0; k < 2; ++k) {
    e.set_f64(8 + 4 * k, q[k].w);
    e.set_f64(9 + 4 * k, q[k].x);
    e.set_f64(10 + 4 * k, q[k].y);
    e.set_f64(11 + 4 * k, q[k].z);
  }
  std::int64_t flags = (p.reference_set ? 1 : 0) | (p.quasi_static ? 2 : 0) | (p.finger_lock ? 4 : 0);
  for (std::size_t f = 0; f < kFingerCount; ++f) {
    const FingerState& fs = p.fingers[f];
    if (fs.present) flags |= std::int64_t{1} << (3 + f);
    e.set_f64(kEstFlex + f, fs.flex_deg);
    e.set_f64(kEstClosure + f, fs.closure);
    e.set_f64(kEstFlexRate + f, fs.flex_rate_deg_s);
  }
  e.set_i64(kEstFlags, flags);
  e.end_row();
}

void encode_command(ColumnEncoder& e, TimeUs now_us, const FlightCommand& c) {
  e.set_i64(0, now_us);
  e.set_i64(1, c.now_us - now_us);
  e.set_f64(2, c.forward_m_s);
  e.set_f64(3, c.right_m_s);
  e.set_f64(4, c.down_m_s);
  e.set_f64(5, c.yaw_rate_deg_s);
  e.set_f64(6, c.altitude_target_m);
  e.set_i64(7, static_cast<std::int64_t>(c.gripper));
  e.set_i64(8, (c.motion_enabled ? 1 : 0) | (c.glove_fresh ? 2 : 0));
  e.end_row();
}

void encode_telemetry(ColumnEncoder& e, const Telemetry& t) {
  e.set_i64(0, t.now_us);
  e.set_f64(1, t.pos_ned_m.x);
  e.set_f64(2, t.pos_ned_m.y);
  e.set_f64(3, t.altitude_m());
  e.set_f64(4, t.vel_ned_m_s.x);
  e.set_f64(5, t.vel_ned_m_s.y);
  e.set_f64(6, t.vel_ned_m_s.z);
  e.set_f64(7, t.ground_speed_m_s());
  e.set_f64(8, t.roll_rad * kRadToDeg);
  e.set_f64(9, t.pitch_rad * kRadToDeg);
  e.set_f64(10, t.yaw_rad * kRadToDeg);
  e.set_f64(11, t.battery_v);
  e.set_f64(12, t.battery_pct);
  e.set_i64(13, (t.link_ok ? 1 : 0) | (t.armed ? 2 : 0) | (t.gripper_closed ? 4 : 0));
  e.set_i64(14, static_cast<std::int64_t>(t.landed));
  e.set_text(15, t.mode);
  const double cy = std::cos(t.yaw_rad), sy = std::sin(t.yaw_rad);
  e.set_f64(16, t.vel_ned_m_s.x * cy + t.vel_ned_m_s.y * sy);
  e.set_f64(17, -t.vel_ned_m_s.x * sy + t.vel_ned_m_s.y * cy);
  e.end_row();
}

void encode_haptic(ColumnEncoder& e, TimeUs now_us, const HapticCue& c) {
  e.set_i64(0, now_us);
  e.set_i64(1, c.level);
  e.set_f64(2, c.intensity);
  e.set_i64(3, static_cast<std::int64_t>(c.pattern));
  e.set_i64(4, c.period_ms);
  e.set_i64(5, c.ttl_ms);
  e.end_row();
}

void decode_commands(const ColumnDecoder& d, std::vector<CommandRow>& out) {
  std::vector<std::int64_t> t, off, grip, flags;
  std::vector<double> v[5];
  d.read_i64(0, t);
  d.read_i64(1, off);
  for (std::size_t k = 0; k < 5; ++k) d.read_f64(2 + k, v[k]);
  d.read_i64(7, grip);
  d.read_i64(8, flags);
  for (std::size_t i = 0; i < d.rows(); ++i) {
    CommandRow r;
    r.now_us = t[i];
    FlightCommand& c = r.command;
    // Wrapping: a damaged block's offset may overflow the sum (signed overflow is UB).
    c.now_us = static_cast<TimeUs>(static_cast<std::uint64_t>(t[i]) + static_cast<std::uint64_t>(off[i]));
    c.forward_m_s = v[0][i];
    c.right_m_s = v[1][i];
    c.down_m_s = v[2][i];
    c.yaw_rate_deg_s = v[3][i];
    c.altitude_target_m = v[4][i];
    c.gripper = static_cast<GripperAction>(grip[i]);
    c.motion_enabled = flags[i] & 1;
    c.glove_fresh = flags[i] & 2;
    out.push_back(r);
  }
}

void decode_haptics(const ColumnDecoder& d, std::vector<HapticRow>& out) {
  std::vector<std::int64_t> t, level, pattern, period, ttl;
  std::vector<double> intensity;
  d.read_i64(0, t);
  d.read_i64(1, level);
  d.read_f64(2, intensity);
  d.read_i64(3, pattern);
  d.read_i64(4, period);
  d.read_i64(5, ttl);
  for (std::size_t i = 0; i < d.rows(); ++i) {
    HapticRow r;
    r.now_us = t[i];
    r.cue.level = static_cast<int>(level[i]);
    r.cue.intensity = intensity[i];
    r.cue.pattern = static_cast<HapticPattern>(pattern[i]);
    r.cue.period_ms = static_cast<std::uint32_t>(period[i]);
    r.cue.ttl_ms = static_cast<std::uint32_t>(ttl[i]);
    out.push_back(r);
  }
}

const std::vector<SeriesSpec>& series_specs() {
  static const std::vector<SeriesSpec> specs = build_series();
  return specs;
}

const SeriesSpec* find_series(std::string_view name) {
  for (const SeriesSpec& s : series_specs()) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

}  // namespace g2u::storage
