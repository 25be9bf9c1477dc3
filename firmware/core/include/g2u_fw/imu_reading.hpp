// The glove's view of its IMUs: slot names (protocol v1 keys) and one reading in sensor units.
#pragma once

#include <array>
#include <cstdint>

namespace g2u::fw {

/// IMU slots in protocol order; the wrist (back of the hand) is mandatory in every frame.
enum class ImuSlot : std::uint8_t { wrist = 0, thumb, index, middle, ring, little };
inline constexpr int kMaxImus = 6;
/// Protocol v1 keys of the slots, indexed by ImuSlot.
inline constexpr std::array<const char*, kMaxImus> kImuSlotNames = {"wrist",  "thumb", "index",
                                                                    "middle", "ring",  "little"};
inline constexpr int slot_index(ImuSlot s) { return static_cast<int>(s); }
inline constexpr std::uint8_t slot_bit(ImuSlot s) {
  return static_cast<std::uint8_t>(1u << static_cast<unsigned>(s));
}
/// Mask with every slot set.
inline constexpr std::uint8_t kAllSlotsMask = 0x3F;

/// One sample of one GY-91 (MPU-9250 + AK8963), in sensor units and the sensor's own frame.
struct ImuReading {
  std::array<double, 3> acc_g{};    ///< specific force, g (flat, palm down: (0, 0, +1))
  std::array<double, 3> gyr_dps{};  ///< angular rate, deg/s
  std::array<double, 3> mag_uT{};   ///< magnetic field, uT; meaningful only when has_mag
  bool has_mag = false;
};

/// Everything one protocol v1 frame carries (docs/protocol.md).
struct FrameContent {
  std::uint32_t seq = 0;          ///< frame counter, wraps
  std::uint64_t t_us = 0;         ///< glove clock at sampling, microseconds
  std::uint8_t present_mask = 0;  ///< bit slot_index(s) set when imu[s] is in the frame
  std::array<ImuReading, kMaxImus> imu{};
  double bat_v = -1.0;    ///< battery voltage, V; negative or non-finite = omitted
  std::uint32_t btn = 0;  ///< button bits; bit 0 = Reset pose
};

}  // namespace g2u::fw
