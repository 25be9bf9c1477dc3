// Boot-time zero-offset (gyro bias) compensation: averages every IMU's gyro while the hand is
// still; if the hand moves the window restarts and the status says so; after max_attempts it
// gives up and the glove streams uncompensated readings.
#pragma once

#include <array>
#include <cstdint>

#include "g2u_fw/imu_reading.hpp"

namespace g2u::fw {

enum class ZeroOffsetStatus : std::uint8_t {
  collecting,  ///< averaging; no offset applied yet
  moving,      ///< the hand moved during this sample: the window restarted (signal it)
  calibrated,  ///< offsets known and applied
  failed       ///< gave up after max_attempts windows spoiled by motion; nothing applied
};
const char* to_string(ZeroOffsetStatus s);

class ZeroOffset {
 public:
  struct Params {
    double duration_s = 1.0;        ///< still time to average, s; default 1.0
    double max_gyro_dev_dps = 2.0;  ///< a gyro axis this far from the window's first sample = moving
    double max_acc_dev_g = 0.03;    ///< an accelerometer axis this far from the first sample = moving
    int max_attempts = 10;          ///< windows spoiled by motion before giving up; default 10
  };
  struct State {
    ZeroOffsetStatus status = ZeroOffsetStatus::collecting;
    int attempts = 0;  ///< windows restarted by motion so far
    std::uint64_t window_start_us = 0;
    std::uint32_t count = 0;  ///< samples in the current window
    std::uint8_t mask = 0;    ///< IMUs seen in the window (a changed set restarts it)
    std::array<std::array<double, 3>, kMaxImus> gyr_sum{};
    std::array<std::array<double, 3>, kMaxImus> gyr_first{};
    std::array<std::array<double, 3>, kMaxImus> acc_first{};
    std::array<std::array<double, 3>, kMaxImus> offset_dps{};  ///< valid when calibrated
  };

  ZeroOffset() : ZeroOffset(Params{}) {}
  explicit ZeroOffset(const Params& p) : params_(p) {}

  /// Feeds one (filtered) sample of the IMUs in mask at glove time t_us; returns the status.
  ZeroOffsetStatus update(std::uint64_t t_us, const std::array<ImuReading, kMaxImus>& imu, std::uint8_t mask);
  /// Subtracts the gyro offset of slot from r when calibrated (no-op otherwise).
  void apply(int slot, ImuReading& r) const;

  ZeroOffsetStatus status() const { return state_.status; }
  const State& state() const { return state_; }
  void set_state(const State& s) { state_ = s; }
  void reset() { state_ = State{}; }

 private:
  void restart(std::uint64_t t_us, const std::array<ImuReading, kMaxImus>& imu, std::uint8_t mask);
  Params params_;
  State state_{};
};

}  // namespace g2u::fw
