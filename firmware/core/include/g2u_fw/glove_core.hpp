// The glove firmware core: per-IMU median filter, boot zero-offset, button, battery, frame
// encoding and the haptic player, behind one object the board shell calls with time and readings.
// No I/O: the shell reads sensors, owns the socket and drives the motors.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "g2u_fw/battery.hpp"
#include "g2u_fw/button.hpp"
#include "g2u_fw/frame_encoder.hpp"
#include "g2u_fw/frame_signer.hpp"
#include "g2u_fw/haptic_player.hpp"
#include "g2u_fw/imu_reading.hpp"
#include "g2u_fw/median_filter.hpp"
#include "g2u_fw/zero_offset.hpp"

namespace g2u::fw {

struct GloveCoreParams {
  char glove_id[kMaxGloveIdChars + 1] = "G2U-01";  ///< "glove" field; [A-Za-z0-9_.-], 1..16 chars
  /// IMUs fitted (bit slot_index); default wrist + thumb + index + middle. The wrist is required.
  std::uint8_t layout_mask = slot_bit(ImuSlot::wrist) | slot_bit(ImuSlot::thumb) | slot_bit(ImuSlot::index) |
                             slot_bit(ImuSlot::middle);
  bool send_mag = true;             ///< include "mag" for IMUs whose reading has it
  int median_half_width = 1;        ///< median window 2n+1 per channel (paper eq. 1); default n = 1
  bool zero_offset_enabled = true;  ///< boot gyro-bias averaging; default on
  ZeroOffset::Params zero_offset{};
  Debouncer::Params button{};
  BatteryMonitor::Params battery{};
  /// Authenticated frames (docs/protocol.md): with sign set, every frame carries `boot` and the
  /// HMAC tag made with key. boot must grow at every power-up (the ESP32 keeps it in NVS).
  bool sign = false;
  GloveKey key{};
  std::uint32_t boot = 0;
};

/// Outcome of one sample.
struct SampleResult {
  std::size_t len = 0;  ///< frame bytes written (0 = no frame, see error)
  EncodeError error = EncodeError::none;
  std::uint32_t seq = 0;  ///< seq of the frame written
  ZeroOffsetStatus zero = ZeroOffsetStatus::collecting;
  bool button = false;  ///< debounced Reset-pose button
};

struct GloveCoreCounters {
  std::uint64_t frames = 0;         ///< frames encoded
  std::uint64_t encode_errors = 0;  ///< samples that produced no frame
  std::uint64_t haptic_ok = 0;      ///< haptic commands accepted
  std::uint64_t haptic_bad = 0;     ///< malformed haptic datagrams
};

class GloveCore {
 public:
  GloveCore() : GloveCore(GloveCoreParams{}) {}
  explicit GloveCore(const GloveCoreParams& p);

  void set_battery_hook(BatteryHook h) { battery_.set_hook(h); }

  /// One sampling instant. t_us: glove clock at sampling (becomes the frame's t_us). raw: readings
  /// in sensor units for the slots in read_ok_mask (the IMUs read successfully; others ignored);
  /// button_raw: the button's raw level. Writes a frame into out (cap >= max_frame_bytes()).
  SampleResult sample(std::uint64_t t_us, const std::array<ImuReading, kMaxImus>& raw,
                      std::uint8_t read_ok_mask, bool button_raw, char* out, std::size_t cap);

  /// A datagram from the console (haptic command); returns what the player did.
  HapticEvent on_datagram(const char* data, std::size_t len, std::uint64_t now_us);
  /// Ttl check; call every sample (sample() does not, so the shell sees the event).
  HapticEvent update_haptics(std::uint64_t now_us) { return haptics_.update(now_us); }
  MotorOutput motor_output(std::uint64_t now_us) const { return haptics_.output(now_us); }

  const GloveCoreParams& params() const { return params_; }
  ZeroOffsetStatus zero_status() const { return zero_.status(); }
  const ZeroOffset& zero_offset() const { return zero_; }
  const HapticPlayer& haptics() const { return haptics_; }
  const GloveCoreCounters& counters() const { return counters_; }
  std::uint32_t next_seq() const { return seq_; }

 private:
  GloveCoreParams params_;
  std::array<ImuMedianFilter<7>, kMaxImus> median_;
  ZeroOffset zero_;
  Debouncer button_;
  BatteryMonitor battery_;
  HapticPlayer haptics_;
  GloveCoreCounters counters_{};
  std::uint32_t seq_ = 0;
};

}  // namespace g2u::fw
