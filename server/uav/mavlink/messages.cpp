// Payload layouts of the messages in messages.hpp (byte offsets as in docs/mavlink.md, "Messages").
#include "uav/mavlink/messages.hpp"

#include <algorithm>
#include <cstring>

#include "uav/mavlink/wire.hpp"

namespace g2u::mavlink {

using wire::get;
using wire::put;

void Heartbeat::encode(std::span<std::uint8_t, kMaxLen> out) const {
  std::uint8_t* p = out.data();
  put(p, 0, custom_mode);
  put(p, 4, type);
  put(p, 5, autopilot);
  put(p, 6, base_mode);
  put(p, 7, system_status);
  put(p, 8, mavlink_version);
}

Heartbeat Heartbeat::decode(std::span<const std::uint8_t, kMaxLen> in) {
  const std::uint8_t* p = in.data();
  Heartbeat m;
  m.custom_mode = get<std::uint32_t>(p, 0);
  m.type = get<std::uint8_t>(p, 4);
  m.autopilot = get<std::uint8_t>(p, 5);
  m.base_mode = get<std::uint8_t>(p, 6);
  m.system_status = get<std::uint8_t>(p, 7);
  m.mavlink_version = get<std::uint8_t>(p, 8);
  return m;
}

void SysStatus::encode(std::span<std::uint8_t, kMaxLen> out) const {
  std::uint8_t* p = out.data();
  put(p, 0, sensors_present);
  put(p, 4, sensors_enabled);
  put(p, 8, sensors_health);
  put(p, 12, load_permille);
  put(p, 14, voltage_battery_mV);
  put(p, 16, current_battery_cA);
  put(p, 18, drop_rate_comm_cpct);
  put(p, 20, errors_comm);
  put(p, 22, errors_count1);
  put(p, 24, errors_count2);
  put(p, 26, errors_count3);
  put(p, 28, errors_count4);
  put(p, 30, battery_remaining_pct);
  put(p, 31, sensors_present_extended);
  put(p, 35, sensors_enabled_extended);
  put(p, 39, sensors_health_extended);
}

SysStatus SysStatus::decode(std::span<const std::uint8_t, kMaxLen> in) {
  const std::uint8_t* p = in.data();
  SysStatus m;
  m.sensors_present = get<std::uint32_t>(p, 0);
  m.sensors_enabled = get<std::uint32_t>(p, 4);
  m.sensors_health = get<std::uint32_t>(p, 8);
  m.load_permille = get<std::uint16_t>(p, 12);
  m.voltage_battery_mV = get<std::uint16_t>(p, 14);
  m.current_battery_cA = get<std::int16_t>(p, 16);
  m.drop_rate_comm_cpct = get<std::uint16_t>(p, 18);
  m.errors_comm = get<std::uint16_t>(p, 20);
  m.errors_count1 = get<std::uint16_t>(p, 22);
  m.errors_count2 = get<std::uint16_t>(p, 24);
  m.errors_count3 = get<std::uint16_t>(p, 26);
  m.errors_count4 = get<std::uint16_t>(p, 28);
  m.battery_remaining_pct = get<std::int8_t>(p, 30);
  m.sensors_present_extended = get<std::uint32_t>(p, 31);
  m.sensors_enabled_extended = get<std::uint32_t>(p, 35);
  m.sensors_health_extended = get<std::uint32_t>(p, 39);
  return m;
}

void Attitude::encode(std::span<std::uint8_t, kMaxLen> out) const {
  std::uint8_t* p = out.data();
  put(p, 0, time_boot_ms);
  put(p, 4, roll_rad);
  put(p, 8, pitch_rad);
  put(p, 12, yaw_rad);
  put(p, 16, rollspeed_rad_s);
  put(p, 20, pitchspeed_rad_s);
  put(p, 24, yawspeed_rad_s);
}

Attitude Attitude::decode(std::span<const std::uint8_t, kMaxLen> in) {
  const std::uint8_t* p = in.data();
  Attitude m;
  m.time_boot_ms = get<std::uint32_t>(p, 0);
  m.roll_rad = get<float>(p, 4);
  m.pitch_rad = get<float>(p, 8);
  m.yaw_rad = get<float>(p, 12);
  m.rollspeed_rad_s = get<float>(p, 16);
  m.pitchspeed_rad_s = get<float>(p, 20);
  m.yawspeed_rad_s = get<float>(p, 24);
  return m;
}

void LocalPositionNed::encode(std::span<std::uint8_t, kMaxLen> out) const {
  std::uint8_t* p = out.data();
  put(p, 0, time_boot_ms);
  put(p, 4, x_m);
  put(p, 8, y_m);
  put(p, 12, z_m);
  put(p, 16, vx_m_s);
  put(p, 20, vy_m_s);
  put(p, 24, vz_m_s);
}

LocalPositionNed LocalPositionNed::decode(std::span<const std::uint8_t, kMaxLen> in) {
  const std::uint8_t* p = in.data();
  LocalPositionNed m;
  m.time_boot_ms = get<std::uint32_t>(p, 0);
  m.x_m = get<float>(p, 4);
  m.y_m = get<float>(p, 8);
  m.z_m = get<float>(p, 12);
  m.vx_m_s = get<float>(p, 16);
  m.vy_m_s = get<float>(p, 20);
  m.vz_m_s = get<float>(p, 24);
  return m;
}

void GlobalPositionInt::encode(std::span<std::uint8_t, kMaxLen> out) const {
  std::uint8_t* p = out.data();
  put(p, 0, time_boot_ms);
  put(p, 4, lat_degE7);
  put(p, 8, lon_degE7);
  put(p, 12, alt_mm);
  put(p, 16, relative_alt_mm);
  put(p, 20, vx_cm_s);
  put(p, 22, vy_cm_s);
  put(p, 24, vz_cm_s);
  put(p, 26, hdg_cdeg);
}

GlobalPositionInt GlobalPositionInt::decode(std::span<const std::uint8_t, kMaxLen> in) {
  const std::uint8_t* p = in.data();
  GlobalPositionInt m;
  m.time_boot_ms = get<std::uint32_t>(p, 0);
  m.lat_degE7 = get<std::int32_t>(p, 4);
  m.lon_degE7 = get<std::int32_t>(p, 8);
  m.alt_mm = get<std::int32_t>(p, 12);
  m.relative_alt_mm = get<std::int32_t>(p, 16);
  m.vx_cm_s = get<std::int16_t>(p, 20);
  m.vy_cm_s = get<std::int16_t>(p, 22);
  m.vz_cm_s = get<std::int16_t>(p, 24);
  m.hdg_cdeg = get<std::uint16_t>(p, 26);
  return m;
}

void ManualControl::encode(std::span<std::uint8_t, kMaxLen> out) const {
  std::uint8_t* p = out.data();
  put(p, 0, x);
  put(p, 2, y);
  put(p, 4, z);
  put(p, 6, r);
  put(p, 8, buttons);
  put(p, 10, target);
  put(p, 11, buttons2);
  put(p, 13, enabled_extensions);
  put(p, 14, s);
  put(p, 16, t);
  for (std::size_t i = 0; i < aux.size(); ++i) put(p, 18 + 2 * i, aux[i]);
}

ManualControl ManualControl::decode(std::span<const std::uint8_t, kMaxLen> in) {
  const std::uint8_t* p = in.data();
  ManualControl m;
  m.x = get<std::int16_t>(p, 0);
  m.y = get<std::int16_t>(p, 2);
  m.z = get<std::int16_t>(p, 4);
  m.r = get<std::int16_t>(p, 6);
  m.buttons = get<std::uint16_t>(p, 8);
  m.target = get<std::uint8_t>(p, 10);
  m.buttons2 = get<std::uint16_t>(p, 11);
  m.enabled_extensions = get<std::uint8_t>(p, 13);
  m.s = get<std::int16_t>(p, 14);
  m.t = get<std::int16_t>(p, 16);
  for (std::size_t i = 0; i < m.aux.size(); ++i) m.aux[i] = get<std::int16_t>(p, 18 + 2 * i);
  return m;
}

void VfrHud::encode(std::span<std::uint8_t, kMaxLen> out) const {
  std::uint8_t* p = out.data();
  put(p, 0, airspeed_m_s);
  put(p, 4, groundspeed_m_s);
  put(p, 8, alt_m);
  put(p, 12, climb_m_s);
  put(p, 16, heading_deg);
  put(p, 18, throttle_pct);
}

VfrHud VfrHud::decode(std::span<const std::uint8_t, kMaxLen> in) {
  const std::uint8_t* p = in.data();
  VfrHud m;
  m.airspeed_m_s = get<float>(p, 0);
  m.groundspeed_m_s = get<float>(p, 4);
  m.alt_m = get<float>(p, 8);
  m.climb_m_s = get<float>(p, 12);
  m.heading_deg = get<std::int16_t>(p, 16);
  m.throttle_pct = get<std::uint16_t>(p, 18);
  return m;
}

void CommandLong::encode(std::span<std::uint8_t, kMaxLen> out) const {
  std::uint8_t* p = out.data();
  for (std::size_t i = 0; i < param.size(); ++i) put(p, 4 * i, param[i]);
  put(p, 28, command);
  put(p, 30, target_system);
  put(p, 31, target_component);
  put(p, 32, confirmation);
}

CommandLong CommandLong::decode(std::span<const std::uint8_t, kMaxLen> in) {
  const std::uint8_t* p = in.data();
  CommandLong m;
  for (std::size_t i = 0; i < m.param.size(); ++i) m.param[i] = get<float>(p, 4 * i);
  m.command = get<std::uint16_t>(p, 28);
  m.target_system = get<std::uint8_t>(p, 30);
  m.target_component = get<std::uint8_t>(p, 31);
  m.confirmation = get<std::uint8_t>(p, 32);
  return m;
}

void CommandAck::encode(std::span<std::uint8_t, kMaxLen> out) const {
  std::uint8_t* p = out.data();
  put(p, 0, command);
  put(p, 2, result);
  put(p, 3, progress_pct);
  put(p, 4, result_param2);
  put(p, 8, target_system);
  put(p, 9, target_component);
}

CommandAck CommandAck::decode(std::span<const std::uint8_t, kMaxLen> in) {
  const std::uint8_t* p = in.data();
  CommandAck m;
  m.command = get<std::uint16_t>(p, 0);
  m.result = get<std::uint8_t>(p, 2);
  m.progress_pct = get<std::uint8_t>(p, 3);
  m.result_param2 = get<std::int32_t>(p, 4);
  m.target_system = get<std::uint8_t>(p, 8);
  m.target_component = get<std::uint8_t>(p, 9);
  return m;
}

namespace {

// Bytes 0..49 are common to messages 84 and 85 (the targets of 84 sit at 50/51, its frame at 52).
void put_target_fields(std::uint8_t* p, const PositionTargetFields& f) {
  put(p, 0, f.time_boot_ms);
  put(p, 4, f.x_m);
  put(p, 8, f.y_m);
  put(p, 12, f.z_m);
  put(p, 16, f.vx_m_s);
  put(p, 20, f.vy_m_s);
  put(p, 24, f.vz_m_s);
  put(p, 28, f.afx_m_s2);
  put(p, 32, f.afy_m_s2);
  put(p, 36, f.afz_m_s2);
  put(p, 40, f.yaw_rad);
  put(p, 44, f.yaw_rate_rad_s);
  put(p, 48, f.type_mask);
}

void get_target_fields(const std::uint8_t* p, PositionTargetFields& f) {
  f.time_boot_ms = get<std::uint32_t>(p, 0);
  f.x_m = get<float>(p, 4);
  f.y_m = get<float>(p, 8);
  f.z_m = get<float>(p, 12);
  f.vx_m_s = get<float>(p, 16);
  f.vy_m_s = get<float>(p, 20);
  f.vz_m_s = get<float>(p, 24);
  f.afx_m_s2 = get<float>(p, 28);
  f.afy_m_s2 = get<float>(p, 32);
  f.afz_m_s2 = get<float>(p, 36);
  f.yaw_rad = get<float>(p, 40);
  f.yaw_rate_rad_s = get<float>(p, 44);
  f.type_mask = get<std::uint16_t>(p, 48);
}

}  // namespace

void SetPositionTargetLocalNed::encode(std::span<std::uint8_t, kMaxLen> out) const {
  std::uint8_t* p = out.data();
  put_target_fields(p, *this);
  put(p, 50, target_system);
  put(p, 51, target_component);
  put(p, 52, coordinate_frame);
}

SetPositionTargetLocalNed SetPositionTargetLocalNed::decode(std::span<const std::uint8_t, kMaxLen> in) {
  const std::uint8_t* p = in.data();
  SetPositionTargetLocalNed m;
  get_target_fields(p, m);
  m.target_system = get<std::uint8_t>(p, 50);
  m.target_component = get<std::uint8_t>(p, 51);
  m.coordinate_frame = get<std::uint8_t>(p, 52);
  return m;
}

void PositionTargetLocalNed::encode(std::span<std::uint8_t, kMaxLen> out) const {
  std::uint8_t* p = out.data();
  put_target_fields(p, *this);
  put(p, 50, coordinate_frame);
}

PositionTargetLocalNed PositionTargetLocalNed::decode(std::span<const std::uint8_t, kMaxLen> in) {
  const std::uint8_t* p = in.data();
  PositionTargetLocalNed m;
  get_target_fields(p, m);
  m.coordinate_frame = get<std::uint8_t>(p, 50);
  return m;
}

void BatteryStatus::encode(std::span<std::uint8_t, kMaxLen> out) const {
  std::uint8_t* p = out.data();
  put(p, 0, current_consumed_mAh);
  put(p, 4, energy_consumed_hJ);
  put(p, 8, temperature_cdegC);
  for (std::size_t i = 0; i < voltages_mV.size(); ++i) put(p, 10 + 2 * i, voltages_mV[i]);
  put(p, 30, current_battery_cA);
  put(p, 32, id);
  put(p, 33, battery_function);
  put(p, 34, type);
  put(p, 35, battery_remaining_pct);
  put(p, 36, time_remaining_s);
  put(p, 40, charge_state);
  for (std::size_t i = 0; i < voltages_ext_mV.size(); ++i) put(p, 41 + 2 * i, voltages_ext_mV[i]);
  put(p, 49, mode);
  put(p, 50, fault_bitmask);
}

BatteryStatus BatteryStatus::decode(std::span<const std::uint8_t, kMaxLen> in) {
  const std::uint8_t* p = in.data();
  BatteryStatus m;
  m.current_consumed_mAh = get<std::int32_t>(p, 0);
  m.energy_consumed_hJ = get<std::int32_t>(p, 4);
  m.temperature_cdegC = get<std::int16_t>(p, 8);
  for (std::size_t i = 0; i < m.voltages_mV.size(); ++i) m.voltages_mV[i] = get<std::uint16_t>(p, 10 + 2 * i);
  m.current_battery_cA = get<std::int16_t>(p, 30);
  m.id = get<std::uint8_t>(p, 32);
  m.battery_function = get<std::uint8_t>(p, 33);
  m.type = get<std::uint8_t>(p, 34);
  m.battery_remaining_pct = get<std::int8_t>(p, 35);
  m.time_remaining_s = get<std::int32_t>(p, 36);
  m.charge_state = get<std::uint8_t>(p, 40);
  for (std::size_t i = 0; i < m.voltages_ext_mV.size(); ++i)
    m.voltages_ext_mV[i] = get<std::uint16_t>(p, 41 + 2 * i);
  m.mode = get<std::uint8_t>(p, 49);
  m.fault_bitmask = get<std::uint32_t>(p, 50);
  return m;
}

void ExtendedSysState::encode(std::span<std::uint8_t, kMaxLen> out) const {
  out[0] = vtol_state;
  out[1] = landed_state;
}

ExtendedSysState ExtendedSysState::decode(std::span<const std::uint8_t, kMaxLen> in) {
  ExtendedSysState m;
  m.vtol_state = in[0];
  m.landed_state = in[1];
  return m;
}

std::string Statustext::text_string() const {
  const auto end = std::find(text.begin(), text.end(), '\0');
  return std::string(text.begin(), end);
}

void Statustext::set_text(std::string_view s) {
  text.fill('\0');
  std::copy_n(s.begin(), std::min(s.size(), text.size()), text.begin());
}

void Statustext::encode(std::span<std::uint8_t, kMaxLen> out) const {
  std::uint8_t* p = out.data();
  put(p, 0, severity);
  std::memcpy(p + 1, text.data(), text.size());
  put(p, 51, id);
  put(p, 53, chunk_seq);
}

Statustext Statustext::decode(std::span<const std::uint8_t, kMaxLen> in) {
  const std::uint8_t* p = in.data();
  Statustext m;
  m.severity = get<std::uint8_t>(p, 0);
  std::memcpy(m.text.data(), p + 1, m.text.size());
  m.id = get<std::uint16_t>(p, 51);
  m.chunk_seq = get<std::uint8_t>(p, 53);
  return m;
}

}  // namespace g2u::mavlink
