// MAVLink codec: reference test vectors, CRC, truncation and a round trip of every message type.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <tuple>

#include "uav/mavlink/codec.hpp"
#include "uav/mavlink/crc.hpp"

namespace g2u::mavlink {
namespace {

std::string hex(const std::vector<std::uint8_t>& v) {
  std::string s;
  char b[3];
  for (const auto x : v) {
    std::snprintf(b, sizeof b, "%02x", x);
    s += b;
  }
  return s;
}

TEST(MavlinkCrc, CheckValueOfCrc16Mcrf4xx) {
  const std::string s = "123456789";
  const auto crc = crc_calculate(std::span(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()));
  EXPECT_EQ(crc, 0x6F91);  // the catalogued check value of CRC-16/MCRF4XX
}

// Three reference frames (sysid 255, compid 190), byte for byte. Independently, the frames we
// encode are re-serialized byte for byte by node-mavlink (tests/crosscheck/mavlink_crosscheck.mjs).
TEST(MavlinkVectors, HeartbeatSeq0) {
  Encoder e(255, 190);
  Heartbeat hb;
  hb.type = kMavTypeGcs;
  hb.autopilot = kAutopilotInvalid;
  hb.system_status = kStateActive;
  EXPECT_EQ(hex(e.encode(hb)), "fd09000000ffbe0000000000000006080004033d48");
  EXPECT_EQ(e.next_seq(), 1);
}

TEST(MavlinkVectors, SetPositionTargetSeq1) {
  Encoder e(255, 190);
  e.set_next_seq(1);
  SetPositionTargetLocalNed sp;
  sp.time_boot_ms = 1000;
  sp.target_system = 1;
  sp.target_component = 1;
  sp.coordinate_frame = kFrameBodyNed;
  sp.type_mask = type_mask::kVelocityYawRate;
  sp.vx_m_s = 1.5f;
  sp.vy_m_s = -0.5f;
  sp.yaw_rate_rad_s = 0.2f;
  EXPECT_EQ(hex(e.encode(sp)),
            "fd35000001ffbe540000e80300000000000000000000000000000000c03f000000bf00000000000000000000"
            "00000000000000000000cdcc4c3ec705010108d7ec");
}

TEST(MavlinkVectors, CommandLongArmSeq3Truncated) {
  Encoder e(255, 190);
  e.set_next_seq(3);
  CommandLong c;
  c.command = kCmdComponentArmDisarm;
  c.param[0] = 1.0f;
  c.target_system = 1;
  c.target_component = 1;
  const auto frame = e.encode(c);
  EXPECT_EQ(frame[1], 32);  // confirmation 0 truncated
  EXPECT_EQ(hex(frame),
            "fd20000003ffbe4c00000000803f00000000000000000000000000000000000000000000000090010101ac91");
}

TEST(MavlinkEncoder, AllZeroPayloadKeepsFirstByte) {
  Encoder e(1, 1);
  const auto frame = e.encode(ExtendedSysState{});
  ASSERT_EQ(frame.size(), kHeaderLen + 1 + kChecksumLen);
  EXPECT_EQ(frame[1], 1);
  EXPECT_EQ(frame[kHeaderLen], 0);
}

TEST(MavlinkEncoder, SeqWrapsAndMsgidIs24BitLittleEndian) {
  Encoder e(7, 9);
  e.set_next_seq(255);
  std::array<std::uint8_t, kMaxFrameLen> out{};
  const std::uint8_t payload[2] = {5, 0};
  const std::size_t n = e.encode_payload_into(0x123456, 77, payload, out);
  EXPECT_EQ(n, kHeaderLen + 1 + kChecksumLen);
  EXPECT_EQ(out[4], 255);
  EXPECT_EQ(out[5], 7);
  EXPECT_EQ(out[6], 9);
  EXPECT_EQ(out[7], 0x56);
  EXPECT_EQ(out[8], 0x34);
  EXPECT_EQ(out[9], 0x12);
  EXPECT_EQ(e.next_seq(), 0);
}

TEST(MavlinkTable, KnownMessagesMatchReference) {
  // id, len v1, len v2, CRC_EXTRA as in docs/mavlink.md's table (the MAVLink XML definitions;
  // the node-mavlink cross-check compares them with an independent implementation).
  const std::tuple<std::uint32_t, int, int, int> rows[] = {
      {0, 9, 9, 50},     {1, 31, 43, 124},  {30, 28, 28, 39},   {32, 28, 28, 185}, {24, 30, 52, 24},
      {33, 28, 28, 104}, {69, 11, 30, 243}, {74, 20, 20, 20},   {76, 33, 33, 152}, {77, 3, 10, 143},
      {84, 53, 53, 143}, {85, 51, 51, 140}, {147, 36, 54, 154}, {193, 22, 26, 71}, {242, 52, 60, 104},
      {245, 2, 2, 130},  {253, 51, 54, 83}};
  EXPECT_EQ(known_messages().size(), std::size(rows));
  for (const auto& [id, v1, v2, extra] : rows) {
    const MessageInfo* m = find_message_info(id);
    ASSERT_NE(m, nullptr) << id;
    EXPECT_EQ(m->min_len, v1) << m->name;
    EXPECT_EQ(m->max_len, v2) << m->name;
    EXPECT_EQ(m->crc_extra, extra) << m->name;
  }
  EXPECT_EQ(find_message_info(2), nullptr);
  EXPECT_EQ(find_message_info(0x1000000), nullptr);
}

// ---- Round trip of every message type with non-trivial values ----

Heartbeat sample(Heartbeat) {
  return {.custom_mode = 0x00060000,
          .type = 2,
          .autopilot = 12,
          .base_mode = 129,
          .system_status = 4,
          .mavlink_version = 3};
}
SysStatus sample(SysStatus) {
  SysStatus m;
  m.sensors_present = 0x1234567;
  m.sensors_enabled = 0x7654321;
  m.sensors_health = 0xFEDCBA9;
  m.load_permille = 532;
  m.voltage_battery_mV = 16123;
  m.current_battery_cA = -123;
  m.drop_rate_comm_cpct = 17;
  m.errors_comm = 3;
  m.errors_count1 = 1;
  m.errors_count2 = 2;
  m.errors_count3 = 300;
  m.errors_count4 = 40000;
  m.battery_remaining_pct = 87;
  m.sensors_present_extended = 5;
  m.sensors_enabled_extended = 6;
  m.sensors_health_extended = 7;
  return m;
}
Attitude sample(Attitude) { return {123456, 0.1f, -0.2f, 3.0f, -0.01f, 0.02f, -1.5f}; }
LocalPositionNed sample(LocalPositionNed) { return {99, 1.25f, -3.5f, -10.0f, 0.5f, -0.25f, 0.125f}; }
GlobalPositionInt sample(GlobalPositionInt) {
  return {5000, 473977418, 85455939, 488123, 10456, -150, 220, -33, 27000};
}
ManualControl sample(ManualControl) {
  ManualControl m;
  m.x = -1000;
  m.y = 999;
  m.z = 500;
  m.r = -1;
  m.buttons = 0x8001;
  m.target = 1;
  m.buttons2 = 0x0102;
  m.enabled_extensions = 0x03;
  m.s = -300;
  m.t = 300;
  m.aux = {1, -2, 3, -4, 5, -6};
  return m;
}
VfrHud sample(VfrHud) { return {12.5f, 11.25f, 488.5f, -1.5f, 271, 63}; }
CommandLong sample(CommandLong) {
  CommandLong m;
  m.param = {1.0f, 21196.0f, -3.5f, 0.25f, 1e6f, -1e-3f, 10.0f};
  m.command = kCmdComponentArmDisarm;
  m.target_system = 1;
  m.target_component = 1;
  m.confirmation = 2;
  return m;
}
CommandAck sample(CommandAck) { return {kCmdNavTakeoff, kResultInProgress, 40, -77, 255, 190}; }
SetPositionTargetLocalNed sample(SetPositionTargetLocalNed) {
  SetPositionTargetLocalNed m;
  m.time_boot_ms = 4321;
  m.x_m = 1;
  m.y_m = 2;
  m.z_m = -3;
  m.vx_m_s = 1.5f;
  m.vy_m_s = -0.5f;
  m.vz_m_s = 0.25f;
  m.afx_m_s2 = 0.1f;
  m.afy_m_s2 = 0.2f;
  m.afz_m_s2 = 0.3f;
  m.yaw_rad = 1.0f;
  m.yaw_rate_rad_s = -0.2f;
  m.type_mask = type_mask::kVelocityYawRate;
  m.coordinate_frame = kFrameBodyNed;
  m.target_system = 1;
  m.target_component = 1;
  return m;
}
PositionTargetLocalNed sample(PositionTargetLocalNed) {
  PositionTargetLocalNed m;
  static_cast<PositionTargetFields&>(m) = sample(SetPositionTargetLocalNed{});
  m.coordinate_frame = kFrameLocalNed;
  return m;
}
BatteryStatus sample(BatteryStatus) {
  BatteryStatus m;
  m.current_consumed_mAh = 1234;
  m.energy_consumed_hJ = 5678;
  m.temperature_cdegC = -1234;
  m.voltages_mV = {4100, 4101, 4102, 4103, 0xFFFF, 0xFFFF, 0xFFFF, 0xFFFF, 0xFFFF, 0xFFFF};
  m.current_battery_cA = 2500;
  m.id = 1;
  m.battery_function = 1;
  m.type = 1;
  m.battery_remaining_pct = 64;
  m.time_remaining_s = 900;
  m.charge_state = 1;
  m.voltages_ext_mV = {4000, 3999, 0, 1};
  m.mode = 2;
  m.fault_bitmask = 0x80000001u;
  return m;
}
ExtendedSysState sample(ExtendedSysState) { return {0, kLandedInAir}; }
GpsRawInt sample(GpsRawInt) {
  GpsRawInt m;
  m.time_usec = 1234567890123ull;
  m.lat_degE7 = -353632621;
  m.lon_degE7 = 1491652374;
  m.alt_mm = 584070;
  m.eph = 121;
  m.epv = 200;
  m.vel_cm_s = 3;
  m.cog_cdeg = 35999;
  m.fix_type = 6;
  m.satellites_visible = 10;
  m.alt_ellipsoid_mm = -7;
  m.h_acc_mm = 300;
  m.v_acc_mm = 500;
  m.vel_acc_mm_s = 40;
  m.hdg_acc_degE5 = 9;
  m.yaw_cdeg = 1;
  return m;
}
EkfStatusReport sample(EkfStatusReport) { return {0.01f, 0.02f, 0.03f, 0.04f, 0.5f, 0x037F, 0.25f}; }
HomePosition sample(HomePosition) {
  HomePosition m;
  m.latitude_degE7 = -353632621;
  m.longitude_degE7 = 1491652374;
  m.altitude_mm = 584090;
  m.x_m = 0.5f;
  m.y_m = -0.25f;
  m.z_m = 0.125f;
  m.q = {0.5f, 0.5f, -0.5f, 0.5f};
  m.approach_x_m = 1;
  m.approach_y_m = 2;
  m.approach_z_m = 3;
  m.time_usec = 42;
  return m;
}
Statustext sample(Statustext) {
  Statustext m;
  m.severity = 4;
  m.set_text("Offboard mode rejected: no setpoints");
  m.id = 7;
  m.chunk_seq = 1;
  return m;
}

template <class M>
class MavlinkRoundTrip : public ::testing::Test {};
using AllMessages = ::testing::Types<Heartbeat, SysStatus, GpsRawInt, Attitude, LocalPositionNed,
                                     GlobalPositionInt, ManualControl, VfrHud, CommandLong, CommandAck,
                                     SetPositionTargetLocalNed, PositionTargetLocalNed, BatteryStatus,
                                     EkfStatusReport, HomePosition, ExtendedSysState, Statustext>;
TYPED_TEST_SUITE(MavlinkRoundTrip, AllMessages);

TYPED_TEST(MavlinkRoundTrip, EncodeParseDecodeIsExact) {
  using M = TypeParam;
  const M in = sample(M{});
  ASSERT_FALSE(in == M{}) << "sample must differ from defaults";
  Encoder e(42, 43);
  e.set_next_seq(200);
  const auto bytes = e.encode(in);
  Parser p;
  const auto frames = p.feed(bytes);
  ASSERT_EQ(frames.size(), 1u);
  const Frame& f = frames[0];
  EXPECT_EQ(f.msgid, M::kId);
  EXPECT_EQ(f.sysid, 42);
  EXPECT_EQ(f.compid, 43);
  EXPECT_EQ(f.seq, 200);
  EXPECT_LE(f.len, M::kMaxLen);
  EXPECT_EQ(f.wire_size(), bytes.size());
  const auto typed = decode_as<M>(f);
  ASSERT_TRUE(typed.has_value());
  EXPECT_TRUE(*typed == in);
  const auto any = decode(f);
  ASSERT_TRUE(any.has_value());
  ASSERT_TRUE(std::holds_alternative<M>(*any));
  EXPECT_TRUE(std::get<M>(*any) == in);
  // Another type never decodes this frame.
  if constexpr (!std::is_same_v<M, Heartbeat>) {
    EXPECT_FALSE(decode_as<Heartbeat>(f).has_value());
  }
}

TEST(MavlinkMessages, StatustextFullFiftyCharacters) {
  Statustext m;
  const std::string s(60, 'x');
  m.set_text(s);
  EXPECT_EQ(m.text_string(), std::string(50, 'x'));
  m.set_text("short");
  EXPECT_EQ(m.text_string(), "short");
}

TEST(MavlinkMessages, HeartbeatOffsets) {
  // custom_mode 0x00060000 (PX4 OFFBOARD) sits at bytes 0..3, little endian.
  Heartbeat hb;
  hb.custom_mode = 0x00060000;
  std::array<std::uint8_t, Heartbeat::kMaxLen> p{};
  hb.encode(p);
  EXPECT_EQ(p[2], 0x06);
  EXPECT_EQ(p[3], 0x00);
  EXPECT_EQ(p[8], 3);  // mavlink_version
}

}  // namespace
}  // namespace g2u::mavlink
