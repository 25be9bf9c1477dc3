// GY-91 driver: register map from the MPU-9250 Register Map (RM-MPU-9250A-00 rev 1.6) and the
// AK8963 datasheet; see gy91.hpp.
#include "gy91.hpp"

#include "esp_log.h"
#include "freertos/FreeRTOS.h"
#include "freertos/task.h"

namespace g2u::esp32 {
namespace {

constexpr const char* kTag = "gy91";
constexpr int kTimeoutMs = 5;

// MPU-9250 (AD0 low: 0x68)
constexpr std::uint8_t kMpuAddr = 0x68;
constexpr std::uint8_t kSmplrtDiv = 0x19;
constexpr std::uint8_t kConfig = 0x1A;        // DLPF_CFG[2:0]
constexpr std::uint8_t kGyroConfig = 0x1B;    // GYRO_FS_SEL[4:3]
constexpr std::uint8_t kAccelConfig = 0x1C;   // ACCEL_FS_SEL[4:3]
constexpr std::uint8_t kAccelConfig2 = 0x1D;  // A_DLPFCFG[2:0]
constexpr std::uint8_t kIntPinCfg = 0x37;     // BYPASS_EN = bit 1
constexpr std::uint8_t kAccelXoutH = 0x3B;    // 14 bytes: accel xyz, temp, gyro xyz (big endian)
constexpr std::uint8_t kUserCtrl = 0x6A;      // I2C_MST_EN = bit 5 (must be 0 for bypass)
constexpr std::uint8_t kPwrMgmt1 = 0x6B;      // H_RESET = 0x80, CLKSEL = 1 (PLL)
constexpr std::uint8_t kPwrMgmt2 = 0x6C;
constexpr std::uint8_t kWhoAmI = 0x75;  // 0x71 (MPU-9250), 0x73 (MPU-9255)
// Full scales chosen to match the synthetic IMU defaults: +-8 g, +-1000 dps.
constexpr std::uint8_t kAccelFs8g = 2u << 3;
constexpr std::uint8_t kGyroFs1000 = 2u << 3;
constexpr float kAccLsbPerG = 4096.0f;
constexpr float kGyrLsbPerDps = 32.8f;

// AK8963 (on the MPU's auxiliary bus, reachable in bypass mode)
constexpr std::uint8_t kAkAddr = 0x0C;
constexpr std::uint8_t kAkWia = 0x00;    // 0x48
constexpr std::uint8_t kAkSt1 = 0x02;    // DRDY = bit 0
constexpr std::uint8_t kAkHxl = 0x03;    // HXL..HZH little endian, then ST2 (0x09, HOFL = bit 3)
constexpr std::uint8_t kAkCntl1 = 0x0A;  // 0x16 = 16-bit, continuous mode 2 (100 Hz); 0x0F fuse ROM
constexpr std::uint8_t kAkCntl2 = 0x0B;  // SRST = bit 0
constexpr std::uint8_t kAkAsax = 0x10;   // ASAX..ASAZ (fuse ROM)
constexpr float kAkUtPerLsb = 0.15f;     // 16-bit output

std::int16_t be16(const std::uint8_t* p) { return static_cast<std::int16_t>((p[0] << 8) | p[1]); }
std::int16_t le16(const std::uint8_t* p) { return static_cast<std::int16_t>((p[1] << 8) | p[0]); }

}  // namespace

bool Gy91Bus::init(int sda_gpio, int scl_gpio, std::uint8_t mux_addr) {
  i2c_master_bus_config_t bc = {};
  bc.i2c_port = I2C_NUM_0;
  bc.sda_io_num = static_cast<gpio_num_t>(sda_gpio);
  bc.scl_io_num = static_cast<gpio_num_t>(scl_gpio);
  bc.clk_source = I2C_CLK_SRC_DEFAULT;
  bc.glitch_ignore_cnt = 7;
  bc.flags.enable_internal_pullup = true;  // the GY-91 carries 10k pull-ups too
  if (i2c_new_master_bus(&bc, &bus_) != ESP_OK) return false;
  auto add = [this](std::uint8_t addr, i2c_master_dev_handle_t* dev) {
    i2c_device_config_t dc = {};
    dc.dev_addr_length = I2C_ADDR_BIT_LEN_7;
    dc.device_address = addr;
    dc.scl_speed_hz = 400000;
    return i2c_master_bus_add_device(bus_, &dc, dev) == ESP_OK;
  };
  return add(mux_addr, &mux_) && add(kMpuAddr, &mpu_) && add(kAkAddr, &ak_);
}

bool Gy91Bus::select(int ch) {
  if (ch == selected_) return true;
  const std::uint8_t mask = static_cast<std::uint8_t>(1u << ch);  // TCA9548A: one control byte
  if (i2c_master_transmit(mux_, &mask, 1, kTimeoutMs) != ESP_OK) {
    selected_ = -1;
    return false;
  }
  selected_ = ch;
  return true;
}

bool Gy91Bus::write_reg(i2c_master_dev_handle_t dev, std::uint8_t reg, std::uint8_t value) {
  const std::uint8_t b[2] = {reg, value};
  return i2c_master_transmit(dev, b, 2, kTimeoutMs) == ESP_OK;
}

bool Gy91Bus::read_regs(i2c_master_dev_handle_t dev, std::uint8_t reg, std::uint8_t* buf, std::size_t n) {
  return i2c_master_transmit_receive(dev, &reg, 1, buf, n, kTimeoutMs) == ESP_OK;
}

bool Gy91Bus::configure(int ch, bool with_mag) {
  if (!select(ch)) return false;
  std::uint8_t who = 0;
  if (!read_regs(mpu_, kWhoAmI, &who, 1) || (who != 0x71 && who != 0x73)) {
    ESP_LOGW(kTag, "channel %d: no MPU-9250 (WHO_AM_I 0x%02x)", ch, who);
    return false;
  }
  bool ok = write_reg(mpu_, kPwrMgmt1, 0x80);  // reset
  vTaskDelay(pdMS_TO_TICKS(100));
  ok = ok && write_reg(mpu_, kPwrMgmt1, 0x01) && write_reg(mpu_, kPwrMgmt2, 0x00) &&
       write_reg(mpu_, kConfig, 0x02) &&  // gyro DLPF 92 Hz, 1 kHz internal rate
       write_reg(mpu_, kSmplrtDiv, 0x00) && write_reg(mpu_, kGyroConfig, kGyroFs1000) &&
       write_reg(mpu_, kAccelConfig, kAccelFs8g) && write_reg(mpu_, kAccelConfig2, 0x02) &&  // 99 Hz
       write_reg(mpu_, kUserCtrl, 0x00) && write_reg(mpu_, kIntPinCfg, 0x02);                // bypass
  if (!ok || !with_mag) return ok;
  std::uint8_t wia = 0;
  if (!read_regs(ak_, kAkWia, &wia, 1) || wia != 0x48) {
    ESP_LOGW(kTag, "channel %d: no AK8963 (WIA 0x%02x)", ch, wia);
    return false;
  }
  ok = write_reg(ak_, kAkCntl2, 0x01);
  vTaskDelay(pdMS_TO_TICKS(10));
  std::uint8_t asa[3] = {128, 128, 128};
  ok = ok && write_reg(ak_, kAkCntl1, 0x00) && write_reg(ak_, kAkCntl1, 0x0F) &&
       read_regs(ak_, kAkAsax, asa, 3) && write_reg(ak_, kAkCntl1, 0x00);
  vTaskDelay(pdMS_TO_TICKS(10));
  for (int i = 0; i < 3; ++i) mag_adj_[ch][i] = (static_cast<float>(asa[i]) - 128.0f) / 256.0f + 1.0f;
  return ok && write_reg(ak_, kAkCntl1, 0x16);
}

bool Gy91Bus::read(int ch, bool with_mag, fw::ImuReading* out) {
  if (!select(ch)) return false;
  std::uint8_t b[14];
  if (!read_regs(mpu_, kAccelXoutH, b, sizeof b)) return false;
  for (int i = 0; i < 3; ++i) {
    out->acc_g[i] = be16(b + 2 * i) / kAccLsbPerG;
    out->gyr_dps[i] = be16(b + 8 + 2 * i) / kGyrLsbPerDps;
  }
  out->has_mag = false;
  if (!with_mag) return true;
  // The AK8963 makes new data at 100 Hz: between updates the last value is held (as the synthetic
  // IMU does), so every frame carries mag once the first value has arrived.
  out->mag_uT = last_mag_[ch];
  out->has_mag = have_mag_[ch];
  std::uint8_t st1 = 0;
  if (!read_regs(ak_, kAkSt1, &st1, 1) || (st1 & 0x01) == 0) return true;
  std::uint8_t m[7];  // HXL..HZH + ST2 (reading ST2 releases the data registers)
  if (!read_regs(ak_, kAkHxl, m, sizeof m) || (m[6] & 0x08) != 0)
    return true;  // overflow: keep the held value
  // The AK8963 axes differ from the MPU's: x_mag = y_acc, y_mag = x_acc, z_mag = -z_acc.
  const float hx = le16(m + 0) * kAkUtPerLsb * mag_adj_[ch][0];
  const float hy = le16(m + 2) * kAkUtPerLsb * mag_adj_[ch][1];
  const float hz = le16(m + 4) * kAkUtPerLsb * mag_adj_[ch][2];
  last_mag_[ch] = {hy, hx, -hz};
  have_mag_[ch] = true;
  out->mag_uT = last_mag_[ch];
  out->has_mag = true;
  return true;
}

}  // namespace g2u::esp32
