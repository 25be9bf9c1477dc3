// Glove protocol v1 decoder: simdjson On-Demand, one pass over the datagram, validate as we go.
#include "g2u/frame_decoder.hpp"

#include <simdjson.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

namespace g2u {

namespace sj = simdjson::ondemand;

// The field readers are inlined into decode(): simdjson's On-Demand iterators are small structs that,
// passed through out-of-line calls, cost store-forwarding stalls (measured: 3x slower decode).
#define G2U_HOT_INLINE [[gnu::always_inline]] inline

const char* to_string(RejectReason reason) {
  switch (reason) {
    case RejectReason::none:
      return "none";
    case RejectReason::oversized:
      return "oversized";
    case RejectReason::malformed_json:
      return "malformed_json";
    case RejectReason::wrong_version:
      return "wrong_version";
    case RejectReason::missing_field:
      return "missing_field";
    case RejectReason::wrong_type:
      return "wrong_type";
    case RejectReason::missing_wrist:
      return "missing_wrist";
    case RejectReason::unknown_imu:
      return "unknown_imu";
    case RejectReason::wrong_array_length:
      return "wrong_array_length";
    case RejectReason::non_finite:
      return "non_finite";
    case RejectReason::out_of_range:
      return "out_of_range";
    case RejectReason::duplicate_field:
      return "duplicate_field";
    case RejectReason::bad_glove_id:
      return "bad_glove_id";
    case RejectReason::unauthenticated:
      return "unauthenticated";
    case RejectReason::bad_mac:
      return "bad_mac";
    case RejectReason::replayed:
      return "replayed";
    case RejectReason::count:
      break;
  }
  return "unknown";
}

void RejectCounters::add(RejectReason reason) {
  const auto i = static_cast<std::size_t>(reason);
  if (i < by_reason.size()) ++by_reason[i];
}

std::uint64_t RejectCounters::total() const {
  std::uint64_t sum = 0;
  for (std::size_t i = 1; i < by_reason.size(); ++i) sum += by_reason[i];
  return sum;
}

namespace {

/// Result of one field-level step: none or the reason, with the detail written by the caller.
using R = RejectReason;

/// Top-level keys, as bits of a "seen" mask (duplicates and missing required fields).
enum TopKey : unsigned {
  kV = 1u,
  kGlove = 2u,
  kSeq = 4u,
  kTus = 8u,
  kImu = 16u,
  kBat = 32u,
  kBtn = 64u,
  kBoot = 128u
};
inline constexpr unsigned kRequired = kV | kGlove | kSeq | kTus | kImu;
inline constexpr const char* kTopKeyNames[] = {"v", "glove", "seq", "t_us", "imu", "bat_v", "btn", "boot"};

int imu_index(std::string_view name) {
  for (int i = 0; i < kImuCount; ++i) {
    if (name == kImuNames[static_cast<std::size_t>(i)]) return i;
  }
  return -1;
}

bool is_glove_id_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
         c == '-';
}

/// A token a C printf would write for a non-finite value: nan, -nan, inf, -inf, Infinity, NaN...
bool looks_non_finite(std::string_view tok) {
  if (!tok.empty() && (tok[0] == '-' || tok[0] == '+')) tok.remove_prefix(1);
  if (tok.empty()) return false;
  const char c = static_cast<char>(tok[0] | 0x20);  // ASCII lower case
  return c == 'n' ? tok.size() >= 3 && (tok[1] | 0x20) == 'a' && (tok[2] | 0x20) == 'n'
                  : c == 'i' && tok.size() >= 3 && (tok[1] | 0x20) == 'n' && (tok[2] | 0x20) == 'f';
}

bool starts_like_number(std::string_view tok) {
  return !tok.empty() && (tok[0] == '-' || (tok[0] >= '0' && tok[0] <= '9'));
}

/// Classifies a failed numeric read from the simdjson error and the raw token.
R classify_number_error(simdjson::error_code err, sj::value& v) {
  const std::string_view tok = v.raw_json_token();
  if (looks_non_finite(tok)) return R::non_finite;
  switch (err) {
    case simdjson::INCORRECT_TYPE:  // a number that is not an unsigned integer: negative or fractional
      if (!starts_like_number(tok)) return R::wrong_type;
      return tok.find_first_of(".eE") == std::string_view::npos ? R::out_of_range : R::wrong_type;
    case simdjson::NUMBER_OUT_OF_RANGE:
      return R::out_of_range;
    case simdjson::NUMBER_ERROR:
      return starts_like_number(tok) ? R::non_finite : R::malformed_json;
    default:
      return R::malformed_json;
  }
}

}  // namespace

/// Path of a field for the reject detail, joined only when a reject happens (no work per frame).
struct Where {
  const char* a = nullptr;
  const char* b = nullptr;
  const char* c = nullptr;
  Where(const char* x) : a(x) {}  // NOLINT: implicit from a literal on purpose
  Where(const char* x, const char* y, const char* z = nullptr) : a(x), b(y), c(z) {}
  std::string str() const {
    std::string p = a;
    for (const char* part : {b, c}) {
      if (part != nullptr) p.append(".").append(part);
    }
    return p;
  }
};

struct FrameDecoder::Impl {
  DecoderLimits limits;
  sj::parser parser;
  std::vector<char> buf;  ///< datagram copy with simdjson's readable padding behind it
  std::string detail;

  explicit Impl(const DecoderLimits& l)
      : limits(l),
        parser(l.max_datagram_bytes + 1),
        buf(l.max_datagram_bytes + simdjson::SIMDJSON_PADDING, '\0') {}

  [[gnu::noinline, gnu::cold]] R fail(R reason, const Where& where, std::string_view what) {
    detail = where.str();
    detail.append(": ");
    detail.append(what);
    return reason;
  }

  /// Reads an unsigned integer in [0, max]; `where` names the field for the detail.
  G2U_HOT_INLINE R read_uint(sj::value& v, std::uint64_t max, std::uint64_t& out, const Where& where) {
    const auto err = v.get_uint64().get(out);
    if (err != simdjson::SUCCESS) {
      const R r = classify_number_error(err, v);
      return fail(r, where,
                  r == R::wrong_type     ? "expected an unsigned integer"
                  : r == R::out_of_range ? "integer out of range"
                                         : "not a valid integer");
    }
    if (out > max) return fail(R::out_of_range, where, "integer out of range");
    return R::none;
  }

  G2U_HOT_INLINE R read_double(sj::value& v, double& out, const Where& where) {
    const auto err = v.get_double().get(out);
    if (err != simdjson::SUCCESS) {
      const R r = classify_number_error(err, v);
      return fail(r, where, r == R::wrong_type ? "expected a number" : "not a finite number");
    }
    if (!std::isfinite(out)) return fail(R::non_finite, where, "not a finite number");
    return R::none;
  }

  G2U_HOT_INLINE R read_vec3(sj::value& v, double limit, Vec3& out, const char* imu, const char* field);
  G2U_HOT_INLINE R read_imu(sj::value& v, int id, ImuSample& out);
  G2U_HOT_INLINE R read_imus(sj::value& v, GloveFrame& out);
  G2U_HOT_INLINE R read_top_field(sj::field& field, unsigned& seen, GloveFrame& out);
  R decode(std::string_view datagram, GloveFrame& out);
};

R FrameDecoder::Impl::read_vec3(sj::value& v, double limit, Vec3& out, const char* imu, const char* field) {
  sj::array arr;
  if (v.get_array().get(arr) != simdjson::SUCCESS)
    return fail(R::wrong_type, Where("imu", imu, field), "expected an array of 3 numbers");
  double c[3] = {0, 0, 0};
  int n = 0;
  for (auto element : arr) {
    sj::value e;
    if (element.get(e) != simdjson::SUCCESS)
      return fail(R::malformed_json, Where("imu", imu, field), "bad array");
    if (n == 3) return fail(R::wrong_array_length, Where("imu", imu, field), "expected 3 numbers");
    if (const R r = read_double(e, c[n], Where("imu", imu, field)); r != R::none) return r;
    ++n;
  }
  if (n != 3) return fail(R::wrong_array_length, Where("imu", imu, field), "expected 3 numbers");
  for (double x : c) {
    if (std::fabs(x) > limit)
      return fail(R::out_of_range, Where("imu", imu, field), "component beyond the sensor range");
  }
  out = {c[0], c[1], c[2]};
  return R::none;
}

R FrameDecoder::Impl::read_imu(sj::value& v, int id, ImuSample& out) {
  const char* name = kImuNames[static_cast<std::size_t>(id)];
  sj::object obj;
  if (v.get_object().get(obj) != simdjson::SUCCESS)
    return fail(R::wrong_type, Where("imu", name), "expected an object");
  unsigned seen = 0;  // 1 acc, 2 gyr, 4 mag
  for (auto field_result : obj) {
    sj::field f;
    std::string_view key;
    if (std::move(field_result).get(f) != simdjson::SUCCESS ||
        f.unescaped_key().get(key) != simdjson::SUCCESS) {
      return fail(R::malformed_json, Where("imu", name), "bad object");
    }
    unsigned bit = 0;
    Vec3* dst = nullptr;
    double limit = 0.0;
    const char* fname = nullptr;
    if (key == "acc") {
      bit = 1, dst = &out.acc_g, limit = limits.max_abs_acc_g, fname = "acc";
    } else if (key == "gyr") {
      bit = 2, dst = &out.gyr_deg_s, limit = limits.max_abs_gyr_deg_s, fname = "gyr";
    } else if (key == "mag") {
      bit = 4, dst = &out.mag_uT, limit = limits.max_abs_mag_uT, fname = "mag";
    } else {
      continue;  // unknown per-IMU field: ignored (forward compatible)
    }
    if ((seen & bit) != 0) return fail(R::duplicate_field, Where("imu", name, fname), "given twice");
    seen |= bit;
    sj::value value = f.value();
    if (const R r = read_vec3(value, limit, *dst, name, fname); r != R::none) return r;
  }
  if ((seen & 1u) == 0) return fail(R::missing_field, Where("imu", name, "acc"), "missing");
  if ((seen & 2u) == 0) return fail(R::missing_field, Where("imu", name, "gyr"), "missing");
  out.has_mag = (seen & 4u) != 0;
  if (!out.has_mag) out.mag_uT = {};
  return R::none;
}

R FrameDecoder::Impl::read_imus(sj::value& v, GloveFrame& out) {
  sj::object obj;
  if (v.get_object().get(obj) != simdjson::SUCCESS) return fail(R::wrong_type, "imu", "expected an object");
  for (auto field_result : obj) {
    sj::field f;
    std::string_view key;
    if (std::move(field_result).get(f) != simdjson::SUCCESS ||
        f.unescaped_key().get(key) != simdjson::SUCCESS) {
      return fail(R::malformed_json, "imu", "bad object");
    }
    const int id = imu_index(key);
    if (id < 0)
      return fail(R::unknown_imu, "imu",
                  std::string("unknown IMU \"").append(key.substr(0, 32)).append("\""));
    const auto bit = static_cast<std::uint8_t>(1u << id);
    if ((out.present_mask & bit) != 0)
      return fail(R::duplicate_field, Where("imu", kImuNames[static_cast<std::size_t>(id)]), "given twice");
    sj::value value = f.value();
    if (const R r = read_imu(value, id, out.imu[static_cast<std::size_t>(id)]); r != R::none) return r;
    out.present_mask = static_cast<std::uint8_t>(out.present_mask | bit);
  }
  if (!out.has(ImuId::wrist)) return fail(R::missing_wrist, "imu", "no wrist IMU");
  return R::none;
}

R FrameDecoder::Impl::read_top_field(sj::field& f, unsigned& seen, GloveFrame& out) {
  std::string_view key;
  if (f.unescaped_key().get(key) != simdjson::SUCCESS) return fail(R::malformed_json, "frame", "bad key");
  unsigned bit = 0;
  if (key == "v")
    bit = kV;
  else if (key == "glove")
    bit = kGlove;
  else if (key == "seq")
    bit = kSeq;
  else if (key == "t_us")
    bit = kTus;
  else if (key == "imu")
    bit = kImu;
  else if (key == "bat_v")
    bit = kBat;
  else if (key == "btn")
    bit = kBtn;
  else if (key == "boot")
    bit = kBoot;
  else
    return R::none;  // unknown top-level field (and "mac", the authenticator's): ignored
  if ((seen & bit) != 0)
    return fail(R::duplicate_field, Where(kTopKeyNames[std::countr_zero(bit)]), "given twice");
  seen |= bit;
  sj::value v = f.value();
  std::uint64_t u = 0;
  switch (bit) {
    case kV: {
      const auto err = v.get_uint64().get(u);
      if (err != simdjson::SUCCESS) {
        const bool number = starts_like_number(v.raw_json_token());
        return number ? fail(R::wrong_version, "v", "only version 1 is supported")
                      : fail(R::wrong_type, "v", "expected an integer");
      }
      return u == 1 ? R::none : fail(R::wrong_version, "v", "only version 1 is supported");
    }
    case kGlove: {
      std::string_view s;
      if (v.get_string().get(s) != simdjson::SUCCESS)
        return fail(R::wrong_type, "glove", "expected a string");
      if (s.empty() || s.size() > limits.max_glove_id_chars)
        return fail(R::bad_glove_id, "glove", "empty or too long");
      for (char c : s) {
        if (!is_glove_id_char(c)) return fail(R::bad_glove_id, "glove", "characters outside [A-Za-z0-9_.-]");
      }
      out.glove_id.assign(s);
      return R::none;
    }
    case kSeq: {
      const R r = read_uint(v, UINT32_MAX, u, "seq");
      out.seq = static_cast<std::uint32_t>(u);
      return r;
    }
    case kTus:
      return read_uint(v, UINT64_MAX, out.t_us, "t_us");
    case kImu:
      return read_imus(v, out);
    case kBat: {
      if (const R r = read_double(v, out.bat_v, "bat_v"); r != R::none) return r;
      if (out.bat_v < 0.0 || out.bat_v > limits.max_bat_v)
        return fail(R::out_of_range, "bat_v", "outside [0, max_bat_v]");
      return R::none;
    }
    case kBtn: {
      const R r = read_uint(v, UINT32_MAX, u, "btn");
      out.btn = static_cast<std::uint32_t>(u);
      return r;
    }
    case kBoot: {
      const R r = read_uint(v, UINT32_MAX, u, "boot");
      out.boot = static_cast<std::uint32_t>(u);
      out.has_boot = true;
      return r;
    }
    default:
      return R::none;
  }
}

R FrameDecoder::Impl::decode(std::string_view datagram, GloveFrame& out) {
  detail.clear();
  if (datagram.size() > limits.max_datagram_bytes)
    return fail(R::oversized, "frame", "datagram longer than the limit");
  if (datagram.empty()) return fail(R::malformed_json, "frame", "empty datagram");
  std::memcpy(buf.data(), datagram.data(), datagram.size());
  std::memset(buf.data() + datagram.size(), 0, simdjson::SIMDJSON_PADDING);
  sj::document doc;
  if (parser.iterate(buf.data(), datagram.size(), buf.size()).get(doc) != simdjson::SUCCESS) {
    return fail(R::malformed_json, "frame", "not JSON");
  }
  sj::object root;
  if (const auto err = doc.get_object().get(root); err != simdjson::SUCCESS) {
    return err == simdjson::INCORRECT_TYPE ? fail(R::wrong_type, "frame", "expected an object")
                                           : fail(R::malformed_json, "frame", simdjson::error_message(err));
  }
  out.present_mask = 0;
  out.bat_v = std::numeric_limits<double>::quiet_NaN();
  out.btn = 0;
  out.boot = 0;
  out.has_boot = false;
  unsigned seen = 0;
  for (auto field_result : root) {
    sj::field f;
    if (const auto err = std::move(field_result).get(f); err != simdjson::SUCCESS) {
      return fail(R::malformed_json, "frame", simdjson::error_message(err));
    }
    if (const R r = read_top_field(f, seen, out); r != R::none) return r;
  }
  // Iteration stops at the root's closing brace: anything behind it is not one JSON document.
  if (doc.current_location().error() != simdjson::OUT_OF_BOUNDS) {
    return fail(R::malformed_json, "frame", "trailing bytes after the object");
  }
  if ((seen & kRequired) != kRequired) {
    const char* missing = (seen & kV) == 0       ? "v"
                          : (seen & kGlove) == 0 ? "glove"
                          : (seen & kSeq) == 0   ? "seq"
                          : (seen & kTus) == 0   ? "t_us"
                                                 : "imu";
    return fail(R::missing_field, missing, "missing");
  }
  for (int i = 0; i < kImuCount; ++i) {
    if (((out.present_mask >> i) & 1u) == 0) out.imu[static_cast<std::size_t>(i)] = ImuSample{};
  }
  return R::none;
}

FrameDecoder::FrameDecoder() : FrameDecoder(DecoderLimits{}) {}
FrameDecoder::FrameDecoder(const DecoderLimits& limits) : impl_(std::make_unique<Impl>(limits)) {}
FrameDecoder::~FrameDecoder() = default;
FrameDecoder::FrameDecoder(FrameDecoder&&) noexcept = default;
FrameDecoder& FrameDecoder::operator=(FrameDecoder&&) noexcept = default;

RejectReason FrameDecoder::decode(std::string_view datagram, GloveFrame& out) {
  return impl_->decode(datagram, out);
}
const std::string& FrameDecoder::last_detail() const { return impl_->detail; }
const DecoderLimits& FrameDecoder::limits() const { return impl_->limits; }

}  // namespace g2u
