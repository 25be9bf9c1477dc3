// Payload layouts of the vehicle-state messages: GPS_RAW_INT, EKF_STATUS_REPORT, HOME_POSITION.
#include "uav/mavlink/messages.hpp"

#include "uav/mavlink/wire.hpp"

namespace g2u::mavlink {

using wire::get;
using wire::put;

void GpsRawInt::encode(std::span<std::uint8_t, kMaxLen> out) const {
  std::uint8_t* p = out.data();
  put(p, 0, time_usec);
  put(p, 8, lat_degE7);
  put(p, 12, lon_degE7);
  put(p, 16, alt_mm);
  put(p, 20, eph);
  put(p, 22, epv);
  put(p, 24, vel_cm_s);
  put(p, 26, cog_cdeg);
  put(p, 28, fix_type);
  put(p, 29, satellites_visible);
  put(p, 30, alt_ellipsoid_mm);
  put(p, 34, h_acc_mm);
  put(p, 38, v_acc_mm);
  put(p, 42, vel_acc_mm_s);
  put(p, 46, hdg_acc_degE5);
  put(p, 50, yaw_cdeg);
}

GpsRawInt GpsRawInt::decode(std::span<const std::uint8_t, kMaxLen> in) {
  const std::uint8_t* p = in.data();
  GpsRawInt m;
  m.time_usec = get<std::uint64_t>(p, 0);
  m.lat_degE7 = get<std::int32_t>(p, 8);
  m.lon_degE7 = get<std::int32_t>(p, 12);
  m.alt_mm = get<std::int32_t>(p, 16);
  m.eph = get<std::uint16_t>(p, 20);
  m.epv = get<std::uint16_t>(p, 22);
  m.vel_cm_s = get<std::uint16_t>(p, 24);
  m.cog_cdeg = get<std::uint16_t>(p, 26);
  m.fix_type = get<std::uint8_t>(p, 28);
  m.satellites_visible = get<std::uint8_t>(p, 29);
  m.alt_ellipsoid_mm = get<std::int32_t>(p, 30);
  m.h_acc_mm = get<std::uint32_t>(p, 34);
  m.v_acc_mm = get<std::uint32_t>(p, 38);
  m.vel_acc_mm_s = get<std::uint32_t>(p, 42);
  m.hdg_acc_degE5 = get<std::uint32_t>(p, 46);
  m.yaw_cdeg = get<std::uint16_t>(p, 50);
  return m;
}

void EkfStatusReport::encode(std::span<std::uint8_t, kMaxLen> out) const {
  std::uint8_t* p = out.data();
  put(p, 0, velocity_variance);
  put(p, 4, pos_horiz_variance);
  put(p, 8, pos_vert_variance);
  put(p, 12, compass_variance);
  put(p, 16, terrain_alt_variance);
  put(p, 20, flags);
  put(p, 22, airspeed_variance);
}

EkfStatusReport EkfStatusReport::decode(std::span<const std::uint8_t, kMaxLen> in) {
  const std::uint8_t* p = in.data();
  EkfStatusReport m;
  m.velocity_variance = get<float>(p, 0);
  m.pos_horiz_variance = get<float>(p, 4);
  m.pos_vert_variance = get<float>(p, 8);
  m.compass_variance = get<float>(p, 12);
  m.terrain_alt_variance = get<float>(p, 16);
  m.flags = get<std::uint16_t>(p, 20);
  m.airspeed_variance = get<float>(p, 22);
  return m;
}

void HomePosition::encode(std::span<std::uint8_t, kMaxLen> out) const {
  std::uint8_t* p = out.data();
  put(p, 0, latitude_degE7);
  put(p, 4, longitude_degE7);
  put(p, 8, altitude_mm);
  put(p, 12, x_m);
  put(p, 16, y_m);
  put(p, 20, z_m);
  for (std::size_t i = 0; i < 4; ++i) put(p, 24 + 4 * i, q[i]);
  put(p, 40, approach_x_m);
  put(p, 44, approach_y_m);
  put(p, 48, approach_z_m);
  put(p, 52, time_usec);
}

HomePosition HomePosition::decode(std::span<const std::uint8_t, kMaxLen> in) {
  const std::uint8_t* p = in.data();
  HomePosition m;
  m.latitude_degE7 = get<std::int32_t>(p, 0);
  m.longitude_degE7 = get<std::int32_t>(p, 4);
  m.altitude_mm = get<std::int32_t>(p, 8);
  m.x_m = get<float>(p, 12);
  m.y_m = get<float>(p, 16);
  m.z_m = get<float>(p, 20);
  for (std::size_t i = 0; i < 4; ++i) m.q[i] = get<float>(p, 24 + 4 * i);
  m.approach_x_m = get<float>(p, 40);
  m.approach_y_m = get<float>(p, 44);
  m.approach_z_m = get<float>(p, 48);
  m.time_usec = get<std::uint64_t>(p, 52);
  return m;
}

}  // namespace g2u::mavlink
