// Protocol v1 frame encoder: fixed-point JSON into a caller's buffer (see frame_encoder.hpp).
#include "g2u_fw/frame_encoder.hpp"

#include <cmath>
#include <cstring>

namespace g2u::fw {
namespace {

/// Bounded appender over the output buffer; the capacity check at entry makes overflow impossible,
/// the bound here is a second line of defence.
struct Writer {
  char* out;
  std::size_t cap;
  std::size_t len = 0;
  void put(char c) {
    if (len < cap) out[len] = c;
    ++len;
  }
  void put(const char* s) {
    while (*s != '\0') put(*s++);
  }
  void put_uint(std::uint64_t v) {
    char tmp[24];
    int n = 0;
    do {
      tmp[n++] = static_cast<char>('0' + v % 10);
      v /= 10;
    } while (v != 0);
    while (n > 0) put(tmp[--n]);
  }
  void put_fixed(double v, int decimals, double limit) {
    char tmp[24];
    const std::size_t n = format_fixed(v, decimals, limit, tmp);
    for (std::size_t i = 0; i < n; ++i) put(tmp[i]);
  }
  void put_vec(const char* key, const std::array<double, 3>& v, int decimals, double limit) {
    put('"');
    put(key);
    put("\":[");
    for (int i = 0; i < 3; ++i) {
      if (i > 0) put(',');
      put_fixed(v[static_cast<std::size_t>(i)], decimals, limit);
    }
    put(']');
  }
};

bool finite3(const std::array<double, 3>& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

bool all_finite(const FrameContent& c) {
  for (int s = 0; s < kMaxImus; ++s) {
    if (((c.present_mask >> s) & 1u) == 0) continue;
    const ImuReading& r = c.imu[static_cast<std::size_t>(s)];
    if (!finite3(r.acc_g) || !finite3(r.gyr_dps)) return false;
    if (r.has_mag && !finite3(r.mag_uT)) return false;
  }
  return true;
}

}  // namespace

const char* to_string(EncodeError e) {
  switch (e) {
    case EncodeError::none:
      return "none";
    case EncodeError::bad_glove_id:
      return "bad_glove_id";
    case EncodeError::no_wrist:
      return "no_wrist";
    case EncodeError::non_finite:
      return "non_finite";
    case EncodeError::buffer_too_small:
      return "buffer_too_small";
  }
  return "unknown";
}

bool valid_glove_id(const char* id) {
  if (id == nullptr) return false;
  std::size_t n = 0;
  for (; id[n] != '\0'; ++n) {
    if (n >= kMaxGloveIdChars) return false;
    const char ch = id[n];
    const bool ok = (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') ||
                    ch == '_' || ch == '-' || ch == '.';
    if (!ok) return false;
  }
  return n > 0;
}

std::size_t format_fixed(double v, int decimals, double limit, char* out) {
  if (!std::isfinite(v)) v = 0.0;  // callers check first; never write "nan"
  if (v > limit) v = limit;
  if (v < -limit) v = -limit;
  std::int64_t scale = 1;
  for (int i = 0; i < decimals; ++i) scale *= 10;
  const std::int64_t q = std::llround(v * static_cast<double>(scale));
  std::uint64_t mag = static_cast<std::uint64_t>(q < 0 ? -q : q);
  std::size_t n = 0;
  if (q < 0) out[n++] = '-';
  const std::uint64_t ip = mag / static_cast<std::uint64_t>(scale);
  std::uint64_t fp = mag % static_cast<std::uint64_t>(scale);
  char tmp[24];
  int k = 0;
  std::uint64_t t = ip;
  do {
    tmp[k++] = static_cast<char>('0' + t % 10);
    t /= 10;
  } while (t != 0);
  while (k > 0) out[n++] = tmp[--k];
  if (decimals > 0) {
    out[n++] = '.';
    for (int i = decimals - 1; i >= 0; --i) {
      out[n + static_cast<std::size_t>(i)] = static_cast<char>('0' + fp % 10);
      fp /= 10;
    }
    n += static_cast<std::size_t>(decimals);
  }
  return n;
}

std::size_t encode_frame(const char* glove_id, const FrameContent& c, char* out, std::size_t cap,
                         EncodeError* err) {
  EncodeError e = EncodeError::none;
  if (out == nullptr || cap < max_frame_bytes())
    e = EncodeError::buffer_too_small;
  else if (!valid_glove_id(glove_id))
    e = EncodeError::bad_glove_id;
  else if ((c.present_mask & slot_bit(ImuSlot::wrist)) == 0)
    e = EncodeError::no_wrist;
  else if (!all_finite(c))
    e = EncodeError::non_finite;
  if (err != nullptr) *err = e;
  if (e != EncodeError::none) return 0;

  Writer w{out, cap};
  w.put("{\"v\":1,\"glove\":\"");
  w.put(glove_id);
  w.put("\",\"seq\":");
  w.put_uint(c.seq);
  w.put(",\"t_us\":");
  w.put_uint(c.t_us);
  w.put(",\"imu\":{");
  bool first = true;
  for (int s = 0; s < kMaxImus; ++s) {
    if (((c.present_mask >> s) & 1u) == 0) continue;
    const ImuReading& r = c.imu[static_cast<std::size_t>(s)];
    if (!first) w.put(',');
    first = false;
    w.put('"');
    w.put(kImuSlotNames[static_cast<std::size_t>(s)]);
    w.put("\":{");
    w.put_vec("acc", r.acc_g, kAccDecimals, kAccLimit_g);
    w.put(',');
    w.put_vec("gyr", r.gyr_dps, kGyrDecimals, kGyrLimit_dps);
    if (r.has_mag) {
      w.put(',');
      w.put_vec("mag", r.mag_uT, kMagDecimals, kMagLimit_uT);
    }
    w.put('}');
  }
  w.put('}');
  if (std::isfinite(c.bat_v) && c.bat_v >= 0.0) {
    w.put(",\"bat_v\":");
    w.put_fixed(c.bat_v, kBatDecimals, kBatLimit_v);
  }
  w.put(",\"btn\":");
  w.put_uint(c.btn);
  w.put('}');
  if (w.len > cap) {  // unreachable by the static_assert on max_frame_bytes(); refuse, never truncate
    if (err != nullptr) *err = EncodeError::buffer_too_small;
    return 0;
  }
  return w.len;
}

}  // namespace g2u::fw
