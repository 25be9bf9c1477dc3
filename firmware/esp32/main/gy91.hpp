// GY-91 driver (MPU-9250 accel/gyro + AK8963 magnetometer in bypass mode) behind a TCA9548A
// I2C multiplexer: one module per mux channel (wrist = channel 0, thumb..little = 1..5).
#pragma once

#include <array>
#include <cstdint>

#include "driver/i2c_master.h"
#include "g2u_fw/imu_reading.hpp"

namespace g2u::esp32 {

class Gy91Bus {
 public:
  /// Creates the I2C master bus (400 kHz) and the mux/MPU/AK devices. Returns false on failure.
  bool init(int sda_gpio, int scl_gpio, std::uint8_t mux_addr);
  /// Probes and configures the module on mux channel ch (WHO_AM_I, ranges, DLPF, AK8963 16-bit
  /// continuous mode 2). Returns false when the module does not answer.
  bool configure(int ch, bool with_mag);
  /// Reads one sample in the firmware core's units (g, deg/s, uT). Returns false on an I2C error.
  bool read(int ch, bool with_mag, fw::ImuReading* out);

 private:
  bool select(int ch);
  bool write_reg(i2c_master_dev_handle_t dev, std::uint8_t reg, std::uint8_t value);
  bool read_regs(i2c_master_dev_handle_t dev, std::uint8_t reg, std::uint8_t* buf, std::size_t n);

  i2c_master_bus_handle_t bus_ = nullptr;
  i2c_master_dev_handle_t mux_ = nullptr;
  i2c_master_dev_handle_t mpu_ = nullptr;
  i2c_master_dev_handle_t ak_ = nullptr;
  int selected_ = -1;
  float mag_adj_[fw::kMaxImus][3] = {};                ///< AK8963 fuse-ROM sensitivity adjustment per module
  std::array<double, 3> last_mag_[fw::kMaxImus] = {};  ///< held magnetometer value, uT
  bool have_mag_[fw::kMaxImus] = {};
};

}  // namespace g2u::esp32
