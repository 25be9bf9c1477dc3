// Helpers of the libFuzzer targets: an invariant check that aborts (libFuzzer then keeps the input
// as a crash), and a cursor that turns the fuzzer's bytes into small values.
#pragma once

#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

namespace g2u::fuzz {

/// Aborts with the formatted message when ok is false: a broken invariant is a crash like any other.
[[gnu::format(printf, 2, 3)]] inline void check(bool ok, const char* fmt, ...) {
  if (ok) return;
  std::fputs("fuzz invariant broken: ", stderr);
  va_list args;
  va_start(args, fmt);
  std::vfprintf(stderr, fmt, args);
  va_end(args);
  std::fputc('\n', stderr);
  std::abort();
}

/// Reads the fuzzer's input front to back; past the end every read gives 0.
class Cursor {
 public:
  Cursor(const std::uint8_t* data, std::size_t size) : p_(data), end_(data + size) {}
  bool empty() const { return p_ == end_; }
  std::size_t left() const { return static_cast<std::size_t>(end_ - p_); }
  std::uint8_t byte() { return p_ == end_ ? 0 : *p_++; }
  std::uint16_t u16() { return static_cast<std::uint16_t>(byte() | (byte() << 8)); }
  std::uint32_t u32() {
    return static_cast<std::uint32_t>(u16()) | (static_cast<std::uint32_t>(u16()) << 16);
  }
  std::uint64_t u64() {
    return static_cast<std::uint64_t>(u32()) | (static_cast<std::uint64_t>(u32()) << 32);
  }
  /// Up to n bytes (fewer at the end).
  std::string_view take(std::size_t n) {
    if (n > left()) n = left();
    std::string_view s(reinterpret_cast<const char*>(p_), n);
    p_ += n;
    return s;
  }
  std::string_view rest() { return take(left()); }

 private:
  const std::uint8_t* p_;
  const std::uint8_t* end_;
};

/// The input as text.
inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace g2u::fuzz
