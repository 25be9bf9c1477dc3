// Cross-check helper: prints the MAVLink frames the console sends (encode; signed with a key and
// timestamps: sign KEYHEX TS), decodes frames from stdin (decode) or verifies their signatures
// (verify KEYHEX NOW_TS: one Signing for all lines, so stream timestamps carry over), as JSON lines
// with node-mavlink's camelCase field names. Driven by mavlink_crosscheck.mjs.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "uav/mavlink/codec.hpp"
#include "uav/mavlink/signing.hpp"

namespace {

using namespace g2u::mavlink;
using nlohmann::json;

json fields(const Heartbeat& m) {
  return {{"customMode", m.custom_mode},     {"type", m.type},
          {"autopilot", m.autopilot},        {"baseMode", m.base_mode},
          {"systemStatus", m.system_status}, {"mavlinkVersion", m.mavlink_version}};
}
json fields(const SysStatus& m) {
  return {{"onboardControlSensorsPresent", m.sensors_present},
          {"onboardControlSensorsEnabled", m.sensors_enabled},
          {"onboardControlSensorsHealth", m.sensors_health},
          {"load", m.load_permille},
          {"voltageBattery", m.voltage_battery_mV},
          {"currentBattery", m.current_battery_cA},
          {"dropRateComm", m.drop_rate_comm_cpct},
          {"errorsComm", m.errors_comm},
          {"errorsCount1", m.errors_count1},
          {"errorsCount2", m.errors_count2},
          {"errorsCount3", m.errors_count3},
          {"errorsCount4", m.errors_count4},
          {"batteryRemaining", m.battery_remaining_pct},
          {"onboardControlSensorsPresentExtended", m.sensors_present_extended},
          {"onboardControlSensorsEnabledExtended", m.sensors_enabled_extended},
          {"onboardControlSensorsHealthExtended", m.sensors_health_extended}};
}
json fields(const Attitude& m) {
  return {{"timeBootMs", m.time_boot_ms},   {"roll", m.roll_rad},
          {"pitch", m.pitch_rad},           {"yaw", m.yaw_rad},
          {"rollspeed", m.rollspeed_rad_s}, {"pitchspeed", m.pitchspeed_rad_s},
          {"yawspeed", m.yawspeed_rad_s}};
}
json fields(const LocalPositionNed& m) {
  return {{"timeBootMs", m.time_boot_ms},
          {"x", m.x_m},
          {"y", m.y_m},
          {"z", m.z_m},
          {"vx", m.vx_m_s},
          {"vy", m.vy_m_s},
          {"vz", m.vz_m_s}};
}
json fields(const GlobalPositionInt& m) {
  return {{"timeBootMs", m.time_boot_ms},
          {"lat", m.lat_degE7},
          {"lon", m.lon_degE7},
          {"alt", m.alt_mm},
          {"relativeAlt", m.relative_alt_mm},
          {"vx", m.vx_cm_s},
          {"vy", m.vy_cm_s},
          {"vz", m.vz_cm_s},
          {"hdg", m.hdg_cdeg}};
}
json fields(const ManualControl& m) {
  json j = {{"x", m.x},
            {"y", m.y},
            {"z", m.z},
            {"r", m.r},
            {"buttons", m.buttons},
            {"target", m.target},
            {"buttons2", m.buttons2},
            {"enabledExtensions", m.enabled_extensions},
            {"s", m.s},
            {"t", m.t}};
  for (std::size_t i = 0; i < m.aux.size(); ++i) j["aux" + std::to_string(i + 1)] = m.aux[i];
  return j;
}
json fields(const VfrHud& m) {
  return {{"airspeed", m.airspeed_m_s}, {"groundspeed", m.groundspeed_m_s}, {"alt", m.alt_m},
          {"climb", m.climb_m_s},       {"heading", m.heading_deg},         {"throttle", m.throttle_pct}};
}
json fields(const CommandLong& m) {
  json j = {{"command", m.command},
            {"targetSystem", m.target_system},
            {"targetComponent", m.target_component},
            {"confirmation", m.confirmation}};
  for (std::size_t i = 0; i < m.param.size(); ++i) j["_param" + std::to_string(i + 1)] = m.param[i];
  return j;
}
json fields(const CommandAck& m) {
  return {{"command", m.command},
          {"result", m.result},
          {"progress", m.progress_pct},
          {"resultParam2", m.result_param2},
          {"targetSystem", m.target_system},
          {"targetComponent", m.target_component}};
}
json target_fields(const PositionTargetFields& m) {
  return {{"timeBootMs", m.time_boot_ms},
          {"x", m.x_m},
          {"y", m.y_m},
          {"z", m.z_m},
          {"vx", m.vx_m_s},
          {"vy", m.vy_m_s},
          {"vz", m.vz_m_s},
          {"afx", m.afx_m_s2},
          {"afy", m.afy_m_s2},
          {"afz", m.afz_m_s2},
          {"yaw", m.yaw_rad},
          {"yawRate", m.yaw_rate_rad_s},
          {"typeMask", m.type_mask},
          {"coordinateFrame", m.coordinate_frame}};
}
json fields(const SetPositionTargetLocalNed& m) {
  json j = target_fields(m);
  j["targetSystem"] = m.target_system;
  j["targetComponent"] = m.target_component;
  return j;
}
json fields(const PositionTargetLocalNed& m) { return target_fields(m); }
json fields(const BatteryStatus& m) {
  return {{"currentConsumed", m.current_consumed_mAh},
          {"energyConsumed", m.energy_consumed_hJ},
          {"temperature", m.temperature_cdegC},
          {"voltages", m.voltages_mV},
          {"currentBattery", m.current_battery_cA},
          {"id", m.id},
          {"batteryFunction", m.battery_function},
          {"type", m.type},
          {"batteryRemaining", m.battery_remaining_pct},
          {"timeRemaining", m.time_remaining_s},
          {"chargeState", m.charge_state},
          {"voltagesExt", m.voltages_ext_mV},
          {"mode", m.mode},
          {"faultBitmask", m.fault_bitmask}};
}
json fields(const ExtendedSysState& m) {
  return {{"vtolState", m.vtol_state}, {"landedState", m.landed_state}};
}
json fields(const GpsRawInt& m) {
  return {{"timeUsec", m.time_usec},
          {"lat", m.lat_degE7},
          {"lon", m.lon_degE7},
          {"alt", m.alt_mm},
          {"eph", m.eph},
          {"epv", m.epv},
          {"vel", m.vel_cm_s},
          {"cog", m.cog_cdeg},
          {"fixType", m.fix_type},
          {"satellitesVisible", m.satellites_visible},
          {"altEllipsoid", m.alt_ellipsoid_mm},
          {"hAcc", m.h_acc_mm},
          {"vAcc", m.v_acc_mm},
          {"velAcc", m.vel_acc_mm_s},
          {"hdgAcc", m.hdg_acc_degE5},
          {"yaw", m.yaw_cdeg}};
}
json fields(const EkfStatusReport& m) {
  return {{"velocityVariance", m.velocity_variance},      {"posHorizVariance", m.pos_horiz_variance},
          {"posVertVariance", m.pos_vert_variance},       {"compassVariance", m.compass_variance},
          {"terrainAltVariance", m.terrain_alt_variance}, {"flags", m.flags},
          {"airspeedVariance", m.airspeed_variance}};
}
json fields(const HomePosition& m) {
  return {{"latitude", m.latitude_degE7},
          {"longitude", m.longitude_degE7},
          {"altitude", m.altitude_mm},
          {"x", m.x_m},
          {"y", m.y_m},
          {"z", m.z_m},
          {"q", m.q},
          {"approachX", m.approach_x_m},
          {"approachY", m.approach_y_m},
          {"approachZ", m.approach_z_m},
          {"timeUsec", m.time_usec}};
}
json fields(const Statustext& m) {
  return {{"severity", m.severity}, {"text", m.text_string()}, {"id", m.id}, {"chunkSeq", m.chunk_seq}};
}

std::string to_hex(const std::vector<std::uint8_t>& v) {
  static const char* d = "0123456789abcdef";
  std::string s;
  for (const auto b : v) {
    s += d[b >> 4];
    s += d[b & 15];
  }
  return s;
}

Signing* g_signer = nullptr;  // sign mode: every emitted frame is signed
std::uint64_t g_sign_ts = 0;  // the clock passed to it (advanced 1 s per frame)

template <class M>
void emit(Encoder& e, const M& m) {
  json j = {{"name", M::kName},   {"msgid", M::kId},      {"seq", e.next_seq()},
            {"sysid", e.sysid()}, {"compid", e.compid()}, {"fields", fields(m)}};
  std::vector<std::uint8_t> f = e.encode(m);
  if (g_signer != nullptr) {
    if (!g_signer->sign(f, g_sign_ts)) std::fprintf(stderr, "cannot sign %s\n", M::kName);
    j["timestamp"] = g_signer->timestamp();
    g_sign_ts += 100'000;
  }
  j["hex"] = to_hex(f);
  std::cout << j.dump() << "\n";
}

SetPositionTargetLocalNed velocity_setpoint(std::uint32_t t_ms, float fwd, float right, float down,
                                            float yaw_rate) {
  SetPositionTargetLocalNed sp;
  sp.time_boot_ms = t_ms;
  sp.target_system = 1;
  sp.target_component = 1;
  sp.coordinate_frame = kFrameBodyNed;
  sp.type_mask = type_mask::kVelocityYawRate;
  sp.vx_m_s = fwd;
  sp.vy_m_s = right;
  sp.vz_m_s = down;
  sp.yaw_rate_rad_s = yaw_rate;
  return sp;
}

CommandLong command(std::uint16_t cmd, std::array<float, 7> p, std::uint8_t confirmation = 0) {
  CommandLong c;
  c.command = cmd;
  c.param = p;
  c.target_system = 1;
  c.target_component = 1;
  c.confirmation = confirmation;
  return c;
}

// The frames the console sends, as the ground station (255, 190).
void encode_all() {
  Encoder e(255, 190);
  Heartbeat hb;
  hb.type = kMavTypeGcs;
  hb.autopilot = kAutopilotInvalid;
  hb.system_status = kStateActive;
  emit(e, hb);
  emit(e, velocity_setpoint(1000, 1.5f, -0.5f, 0.0f, 0.2f));
  emit(e, velocity_setpoint(1050, 0.0f, 0.0f, 0.0f, 0.0f));
  emit(e, velocity_setpoint(1100, -3.25f, 2.0f, -0.75f, -0.6f));
  emit(e, velocity_setpoint(123456789, 10.0f, 0.0f, 0.5f, 1.0f));
  emit(e, velocity_setpoint(7, 0.001f, -0.001f, 1e-7f, -3.14159f));
  emit(e, command(kCmdComponentArmDisarm, {1, 0, 0, 0, 0, 0, 0}));
  emit(e, command(kCmdComponentArmDisarm, {0, 0, 0, 0, 0, 0, 0}));
  emit(e, command(kCmdComponentArmDisarm, {0, 21196, 0, 0, 0, 0, 0}));
  emit(e, command(kCmdNavTakeoff, {0, 0, 0, 0, 0, 0, 2.5f}));
  emit(e, command(kCmdNavLand, {0, 0, 0, 0, 0, 0, 0}));
  emit(e, command(kCmdDoSetMode, {1, 6, 0, 0, 0, 0, 0}));  // PX4 OFFBOARD
  emit(e, command(kCmdDoSetMode, {1, 4, 0, 0, 0, 0, 0}));  // ArduCopter GUIDED
  emit(e, command(kCmdDoGripper, {1, 1, 0, 0, 0, 0, 0}));  // grab
  emit(e, command(kCmdDoGripper, {1, 0, 0, 0, 0, 0, 0}));  // release
  emit(e, command(kCmdSetMessageInterval, {32, 50000, 0, 0, 0, 0, 0}));
  emit(e, command(kCmdSetMessageInterval, {30, 20000, 0, 0, 0, 0, 0}, 2));  // a retry
}

std::vector<std::uint8_t> from_hex(const std::string& s) {
  std::vector<std::uint8_t> v;
  for (std::size_t i = 0; i + 1 < s.size(); i += 2)
    v.push_back(static_cast<std::uint8_t>(std::stoul(s.substr(i, 2), nullptr, 16)));
  return v;
}

// One hex frame per line in, one JSON line per line out.
void decode_stdin() {
  std::string line;
  while (std::getline(std::cin, line)) {
    if (line.empty()) continue;
    Parser p;
    const auto frames = p.feed_datagram(from_hex(line));
    json out;
    if (frames.size() != 1) {
      const auto& c = p.counters();
      out = {{"error", "expected one frame, got " + std::to_string(frames.size())},
             {"bad_crc", c.bad_crc},
             {"unknown_msgid", c.unknown_msgid},
             {"garbage_bytes", c.garbage_bytes}};
    } else {
      const Frame& f = frames[0];
      out = {{"msgid", f.msgid},   {"seq", f.seq}, {"sysid", f.sysid},
             {"compid", f.compid}, {"len", f.len}, {"crc", f.checksum}};
      if (const auto m = decode(f)) {
        std::visit(
            [&](const auto& msg) {
              out["name"] = msg.kName;
              out["fields"] = fields(msg);
            },
            *m);
      } else {
        out["error"] = "not decodable";
      }
    }
    std::cout << out.dump() << std::endl;
  }
}

// One hex frame per line in, its signature verdict out: {"verdict": ..., "msgid": ...}.
void verify_stdin(Signing& s, std::uint64_t now_ts) {
  std::string line;
  while (std::getline(std::cin, line)) {
    if (line.empty()) continue;
    Parser p;
    const auto frames = p.feed_datagram(from_hex(line));
    json out;
    if (frames.size() != 1) {
      out = {{"error", "expected one frame, got " + std::to_string(frames.size())},
             {"bad_crc", p.counters().bad_crc}};
    } else {
      out = {{"verdict", to_string(s.check(frames[0], now_ts))}, {"msgid", frames[0].msgid}};
    }
    std::cout << out.dump() << std::endl;
  }
}

SigningKey key_arg(const char* text) {
  std::string err;
  const auto k = parse_signing_key(text, &err);
  if (!k) throw std::invalid_argument("bad key: " + err);
  return *k;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "encode") {
    encode_all();
  } else if (mode == "decode") {
    decode_stdin();
  } else if (mode == "sign" && argc == 4) {
    Signing s(key_arg(argv[2]), {UnsignedPolicy::reject, 3});  // link id 3
    g_signer = &s;
    g_sign_ts = std::stoull(argv[3]);
    encode_all();
  } else if (mode == "verify" && argc == 4) {
    Signing s(key_arg(argv[2]));
    verify_stdin(s, std::stoull(argv[3]));
  } else {
    std::fprintf(stderr, "usage: %s encode|decode|sign KEYHEX TS|verify KEYHEX NOW_TS\n", argv[0]);
    return 2;
  }
  return 0;
}
