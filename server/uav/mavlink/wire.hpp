// Little-endian field access at explicit byte offsets of a MAVLink payload (host-order
// independent).
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace g2u::mavlink::wire {

template <class T>
using UnsignedOf =
    std::conditional_t<sizeof(T) == 1, std::uint8_t,
                       std::conditional_t<sizeof(T) == 2, std::uint16_t,
                                          std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;

/// Writes v little-endian at p[off..off+sizeof(T)).
template <class T>
inline void put(std::uint8_t* p, std::size_t off, T v) {
  static_assert(std::is_arithmetic_v<T>);
  auto u = std::bit_cast<UnsignedOf<T>>(v);
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    p[off + i] = static_cast<std::uint8_t>(u & 0xFFu);
    if constexpr (sizeof(T) > 1) u = static_cast<UnsignedOf<T>>(u >> 8);
  }
}

/// Reads a little-endian T from p[off..off+sizeof(T)).
template <class T>
inline T get(const std::uint8_t* p, std::size_t off) {
  static_assert(std::is_arithmetic_v<T>);
  UnsignedOf<T> u = 0;
  for (std::size_t i = sizeof(T); i-- > 0;) {
    if constexpr (sizeof(T) > 1) u = static_cast<UnsignedOf<T>>(u << 8);
    u = static_cast<UnsignedOf<T>>(u | p[off + i]);
  }
  return std::bit_cast<T>(u);
}

}  // namespace g2u::mavlink::wire
