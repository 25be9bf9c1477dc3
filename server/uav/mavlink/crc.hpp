// MAVLink checksum: X.25 / CRC-16/MCRF4XX (poly 0x1021 reflected, init 0xFFFF, no final xor).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace g2u::mavlink {

/// Initial value of the running checksum.
inline constexpr std::uint16_t kCrcInit = 0xFFFF;

/// Adds one byte to a running X.25 checksum (the MAVLink reference algorithm, bytewise).
constexpr std::uint16_t crc_accumulate(std::uint8_t byte, std::uint16_t crc) {
  std::uint8_t tmp = static_cast<std::uint8_t>(byte ^ static_cast<std::uint8_t>(crc & 0xFF));
  tmp = static_cast<std::uint8_t>(tmp ^ static_cast<std::uint8_t>(tmp << 4));
  return static_cast<std::uint16_t>((crc >> 8) ^ (static_cast<std::uint16_t>(tmp) << 8) ^
                                    (static_cast<std::uint16_t>(tmp) << 3) ^ (tmp >> 4));
}

/// Adds a run of bytes to a running checksum.
constexpr std::uint16_t crc_accumulate(std::span<const std::uint8_t> bytes, std::uint16_t crc) {
  for (const std::uint8_t b : bytes) crc = crc_accumulate(b, crc);
  return crc;
}

/// Checksum of a whole run starting from kCrcInit.
constexpr std::uint16_t crc_calculate(std::span<const std::uint8_t> bytes) {
  return crc_accumulate(bytes, kCrcInit);
}

}  // namespace g2u::mavlink
