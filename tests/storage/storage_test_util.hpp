// Helpers for the storage tests and benchmarks: temp directories and realistic synthetic rows.
#pragma once

#include <stdlib.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include "g2u/types.hpp"
#include "g2u_fw/frame_encoder.hpp"

namespace g2u::storage::test {

/// A fresh directory under /tmp, removed with its contents at destruction.
class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/g2u_storage_XXXXXX";
    path_ = ::mkdtemp(tmpl);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// A protocol v1 datagram as the firmware encodes it: wrist (with magnetometer) and four fingers,
/// slow hand motion plus sensor noise, about 600-700 bytes.
class DatagramMaker {
 public:
  explicit DatagramMaker(unsigned seed = 1) : rng_(seed) {}
  std::string next(std::uint32_t seq, std::uint64_t t_us) {
    fw::FrameContent c;
    c.seq = seq;
    c.t_us = t_us;
    c.present_mask = 0x1F;  // wrist, thumb, index, middle, ring
    const double t = static_cast<double>(t_us) * 1e-6;
    for (int s = 0; s < 5; ++s) {
      fw::ImuReading& r = c.imu[static_cast<std::size_t>(s)];
      const double a = 0.3 * std::sin(0.5 * t + s);
      r.acc_g = {std::sin(a) + n(0.004), n(0.004) + 0.1 * std::cos(0.3 * t), std::cos(a) + n(0.004)};
      r.gyr_dps = {15.0 * std::cos(0.5 * t + s) + n(0.1), n(0.1), n(0.1) + 2.0};
      if (s == 0) {
        r.has_mag = true;
        r.mag_uT = {21.0 + n(0.3), -3.5 + n(0.3), -40.2 + n(0.3)};
      }
    }
    c.bat_v = 3.9 - 1e-5 * t;
    char buf[1400];
    fw::EncodeError err{};
    const std::size_t len = fw::encode_frame("G2U-01", c, buf, sizeof buf, &err);
    return std::string(buf, len);
  }

 private:
  double n(double sd) { return std::normal_distribution<double>(0.0, sd)(rng_); }
  std::mt19937 rng_;
};

inline HandPose make_pose(double t_s, std::uint64_t glove_t_us) {
  HandPose p;
  p.t_us = glove_t_us;
  p.reference_set = true;
  p.tilt_forward_deg = 20.0 * std::sin(0.7 * t_s);
  p.tilt_right_deg = 10.0 * std::cos(0.4 * t_s);
  p.yaw_left_deg = 5.0 * std::sin(0.2 * t_s);
  p.wrist_rate_deg_s = {14.0 * std::cos(0.7 * t_s), -4.0 * std::sin(0.4 * t_s), 1.0};
  p.wrist_q = normalized(Quat{1.0, 0.1 * std::sin(t_s), 0.05, 0.02 * std::cos(t_s)});
  p.wrist_rel_q = p.wrist_q;
  for (std::size_t f = 0; f < 4; ++f) {
    p.fingers[f].present = true;
    p.fingers[f].flex_deg = 30.0 + 25.0 * std::sin(0.3 * t_s + static_cast<double>(f));
    p.fingers[f].closure = 0.5 + 0.4 * std::sin(0.3 * t_s + static_cast<double>(f));
    p.fingers[f].flex_rate_deg_s = 7.5 * std::cos(0.3 * t_s + static_cast<double>(f));
  }
  return p;
}

inline FlightCommand make_command(TimeUs now_us, double t_s) {
  FlightCommand c;
  c.now_us = now_us;
  c.forward_m_s = 1.5 * std::sin(0.7 * t_s);
  c.right_m_s = 0.7 * std::cos(0.4 * t_s);
  c.down_m_s = 0.0;
  c.yaw_rate_deg_s = 10.0 * std::sin(0.2 * t_s);
  c.altitude_target_m = 1.5;
  c.motion_enabled = true;
  c.glove_fresh = true;
  return c;
}

inline Telemetry make_telemetry(TimeUs now_us, double t_s) {
  Telemetry t;
  t.now_us = now_us;
  t.link_ok = true;
  t.armed = true;
  t.landed = LandedState::in_air;
  t.mode = "SIM";
  t.pos_ned_m = {3.0 * std::sin(0.1 * t_s), 2.0 * std::cos(0.1 * t_s), -1.5};
  t.vel_ned_m_s = {0.3 * std::cos(0.1 * t_s), -0.2 * std::sin(0.1 * t_s), 0.0};
  t.yaw_rad = 0.1 * t_s;
  t.battery_v = 16.6 - 1e-4 * t_s;
  t.battery_pct = 100.0 - 1e-3 * t_s;
  return t;
}

}  // namespace g2u::storage::test
