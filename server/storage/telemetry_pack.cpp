// Exact binary packing of a Telemetry for the recorded inputs.
#include "storage/telemetry_pack.hpp"

#include <bit>
#include <cstdint>
#include <cstring>

namespace g2u::storage {
namespace {

static_assert(std::endian::native == std::endian::little, "the packed layout assumes a little-endian host");

constexpr std::uint8_t kVersion = 1;
constexpr std::size_t kDoubles = 13;  // pos 3, vel 3, roll, pitch, yaw, battery v, pct, (2 spare = 0)
constexpr std::size_t kFixedBytes = 1 + 8 + 1 + 1 + kDoubles * 8 + 1;

template <class T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

template <class T>
T get(const char*& p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  p += sizeof(T);
  return v;
}

}  // namespace

std::string pack_telemetry(const Telemetry& t) {
  std::string out;
  out.reserve(kFixedBytes + t.mode.size());
  put<std::uint8_t>(out, kVersion);
  put<std::int64_t>(out, t.now_us);
  const auto flags =
      static_cast<std::uint8_t>((t.link_ok ? 1 : 0) | (t.armed ? 2 : 0) | (t.gripper_closed ? 4 : 0));
  put<std::uint8_t>(out, flags);
  put<std::uint8_t>(out, static_cast<std::uint8_t>(t.landed));
  const double d[kDoubles] = {t.pos_ned_m.x,
                              t.pos_ned_m.y,
                              t.pos_ned_m.z,
                              t.vel_ned_m_s.x,
                              t.vel_ned_m_s.y,
                              t.vel_ned_m_s.z,
                              t.roll_rad,
                              t.pitch_rad,
                              t.yaw_rad,
                              t.battery_v,
                              t.battery_pct,
                              0.0,
                              0.0};
  for (double v : d) put<double>(out, v);
  const std::size_t n = t.mode.size() > 255 ? 255 : t.mode.size();
  put<std::uint8_t>(out, static_cast<std::uint8_t>(n));
  out.append(t.mode, 0, n);
  return out;
}

std::optional<Telemetry> unpack_telemetry(std::string_view bytes) {
  if (bytes.size() < kFixedBytes || static_cast<std::uint8_t>(bytes[0]) != kVersion) return std::nullopt;
  const char* p = bytes.data() + 1;
  Telemetry t;
  t.now_us = get<std::int64_t>(p);
  const auto flags = get<std::uint8_t>(p);
  t.link_ok = flags & 1;
  t.armed = flags & 2;
  t.gripper_closed = flags & 4;
  const auto landed = get<std::uint8_t>(p);
  if (landed > static_cast<std::uint8_t>(LandedState::landing)) return std::nullopt;
  t.landed = static_cast<LandedState>(landed);
  double d[kDoubles];
  for (double& v : d) v = get<double>(p);
  t.pos_ned_m = {d[0], d[1], d[2]};
  t.vel_ned_m_s = {d[3], d[4], d[5]};
  t.roll_rad = d[6];
  t.pitch_rad = d[7];
  t.yaw_rad = d[8];
  t.battery_v = d[9];
  t.battery_pct = d[10];
  const auto n = get<std::uint8_t>(p);
  if (bytes.size() != kFixedBytes + n) return std::nullopt;
  t.mode.assign(p, n);
  return t;
}

}  // namespace g2u::storage
