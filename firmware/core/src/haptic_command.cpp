// Haptic command decoder: a bounded recursive-descent JSON reader for one flat object.
#include "g2u_fw/haptic_command.hpp"

#include <cmath>
#include <cstring>
#include <initializer_list>

namespace g2u::fw {
namespace {

constexpr int kMaxDepth = 8;
constexpr std::size_t kMaxString = 32;  // longer strings are read but only their prefix is kept

/// A JSON number as written: integer literals keep their exact value.
struct Number {
  bool is_integer = false;  ///< no fraction and no exponent
  bool negative = false;
  bool overflow = false;  ///< integer digits beyond uint64
  std::uint64_t int_value = 0;
  double value = 0.0;
};

enum class ValueType : std::uint8_t { string, number, boolean, null, object, array };

class Reader {
 public:
  Reader(const char* p, std::size_t n) : p_(p), end_(p + n) {}

  void ws() {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\n' || *p_ == '\r')) ++p_;
  }
  bool at_end() const { return p_ >= end_; }
  char peek() const { return p_ < end_ ? *p_ : '\0'; }
  bool eat(char c) {
    ws();
    if (p_ < end_ && *p_ == c) {
      ++p_;
      return true;
    }
    return false;
  }

  /// Reads a string; keeps up to kMaxString chars (NUL-terminated) in buf.
  bool string(char* buf, std::size_t* kept) {
    ws();
    if (peek() != '"') return false;
    ++p_;
    std::size_t n = 0;
    while (p_ < end_) {
      char c = *p_++;
      if (c == '"') {
        buf[n] = '\0';
        *kept = n;
        return true;
      }
      if (static_cast<unsigned char>(c) < 0x20) return false;
      if (c == '\\') {
        if (p_ >= end_) return false;
        const char e = *p_++;
        if (e == 'u') {
          for (int i = 0; i < 4; ++i) {
            if (p_ >= end_ || !is_hex(*p_)) return false;
            ++p_;
          }
          c = '?';  // non-ASCII never matches a known key or value
        } else if (std::strchr("\"\\/bfnrt", e) != nullptr && e != '\0') {
          c = e == 'n' ? '\n' : e;
        } else {
          return false;
        }
      }
      if (n < kMaxString) buf[n++] = c;
    }
    return false;
  }

  bool number(Number* out) {
    ws();
    Number num;
    const char* start = p_;
    if (peek() == '-') {
      num.negative = true;
      ++p_;
    }
    if (!is_digit(peek())) return false;
    if (peek() == '0' && p_ + 1 < end_ && is_digit(p_[1])) return false;  // leading zero
    double mant = 0.0;
    while (is_digit(peek())) {
      const auto d = static_cast<std::uint64_t>(*p_ - '0');
      if (num.int_value > (UINT64_MAX - d) / 10) num.overflow = true;
      num.int_value = num.int_value * 10 + d;
      mant = mant * 10.0 + static_cast<double>(d);
      ++p_;
    }
    num.is_integer = true;
    int exp10 = 0;
    if (peek() == '.') {
      ++p_;
      num.is_integer = false;
      if (!is_digit(peek())) return false;
      while (is_digit(peek())) {
        mant = mant * 10.0 + static_cast<double>(*p_ - '0');
        --exp10;
        ++p_;
      }
    }
    if (peek() == 'e' || peek() == 'E') {
      ++p_;
      num.is_integer = false;
      bool eneg = false;
      if (peek() == '+' || peek() == '-') eneg = *p_++ == '-';
      if (!is_digit(peek())) return false;
      int e = 0;
      while (is_digit(peek())) {
        if (e < 10000) e = e * 10 + (*p_ - '0');
        ++p_;
      }
      exp10 += eneg ? -e : e;
    }
    num.value = mant * std::pow(10.0, exp10);
    if (num.negative) num.value = -num.value;
    (void)start;
    *out = num;
    return true;
  }

  bool literal(const char* word) {
    const std::size_t n = std::strlen(word);
    if (static_cast<std::size_t>(end_ - p_) < n || std::memcmp(p_, word, n) != 0) return false;
    p_ += n;
    return true;
  }

  /// Skips any value; depth bounds recursion. Sets *too_deep when the bound is hit.
  bool skip(int depth, bool* too_deep) {
    ws();
    const char c = peek();
    if (c == '{' || c == '[') {
      if (depth >= kMaxDepth) {
        *too_deep = true;
        return false;
      }
      ++p_;
      const char close = c == '{' ? '}' : ']';
      if (eat(close)) return true;
      do {
        if (c == '{') {
          char key[kMaxString + 1];
          std::size_t kept = 0;
          if (!string(key, &kept) || !eat(':')) return false;
        }
        if (!skip(depth + 1, too_deep)) return false;
      } while (eat(','));
      return eat(close);
    }
    if (c == '"') {
      char tmp[kMaxString + 1];
      std::size_t kept = 0;
      return string(tmp, &kept);
    }
    if (c == 't') return literal("true");
    if (c == 'f') return literal("false");
    if (c == 'n') return literal("null");
    Number n;
    return number(&n);
  }

  ValueType classify() {
    ws();
    switch (peek()) {
      case '"':
        return ValueType::string;
      case '{':
        return ValueType::object;
      case '[':
        return ValueType::array;
      case 't':
      case 'f':
        return ValueType::boolean;
      case 'n':
        return ValueType::null;
      default:
        return ValueType::number;
    }
  }

 private:
  static bool is_digit(char c) { return c >= '0' && c <= '9'; }
  static bool is_hex(char c) { return is_digit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F'); }
  const char* p_;
  const char* end_;
};

enum Field : int { kV = 0, kType, kSeq, kLevel, kIntensity, kPattern, kPeriod, kTtl, kFieldCount };
constexpr const char* kFieldNames[kFieldCount] = {"v",         "type",    "seq",       "level",
                                                  "intensity", "pattern", "period_ms", "ttl_ms"};

int field_of(const char* key) {
  for (int i = 0; i < kFieldCount; ++i) {
    if (std::strcmp(key, kFieldNames[i]) == 0) return i;
  }
  return -1;
}

/// Raw values of the known fields as parsed (types checked, bounds not yet).
struct Parsed {
  bool seen[kFieldCount] = {};
  Number num[kFieldCount];
  char str[kFieldCount][kMaxString + 1] = {};
};

HapticDecodeResult fail(HapticDecodeError e, int field = -1) {
  return {e, field >= 0 ? kFieldNames[field] : ""};
}

/// Reads the value of known field f into p (type-checked).
HapticDecodeResult read_known(Reader& r, int f, Parsed& p) {
  if (p.seen[f]) return fail(HapticDecodeError::duplicate_key, f);
  p.seen[f] = true;
  const bool wants_string = f == kType || f == kPattern;
  const ValueType t = r.classify();
  if (wants_string) {
    if (t != ValueType::string) return fail(HapticDecodeError::wrong_type, f);
    std::size_t kept = 0;
    if (!r.string(p.str[f], &kept)) return fail(HapticDecodeError::syntax, f);
    return {};
  }
  if (t != ValueType::number) return fail(HapticDecodeError::wrong_type, f);
  if (!r.number(&p.num[f])) return fail(HapticDecodeError::syntax, f);
  if (f != kIntensity && !p.num[f].is_integer) return fail(HapticDecodeError::wrong_type, f);
  return {};
}

HapticDecodeResult parse_object(Reader& r, Parsed& p) {
  r.ws();
  if (r.peek() != '{') {
    bool deep = false;
    return r.skip(0, &deep) ? fail(HapticDecodeError::not_object) : fail(HapticDecodeError::syntax);
  }
  r.eat('{');
  if (!r.eat('}')) {
    do {
      char key[kMaxString + 1];
      std::size_t kept = 0;
      if (!r.string(key, &kept) || !r.eat(':')) return fail(HapticDecodeError::syntax);
      const int f = field_of(key);
      if (f >= 0) {
        const HapticDecodeResult res = read_known(r, f, p);
        if (!res.ok()) return res;
      } else {
        bool deep = false;
        if (!r.skip(1, &deep)) return fail(deep ? HapticDecodeError::too_deep : HapticDecodeError::syntax);
      }
    } while (r.eat(','));
    if (!r.eat('}')) return fail(HapticDecodeError::syntax);
  }
  r.ws();
  if (!r.at_end()) return fail(HapticDecodeError::syntax);
  return {};
}

/// Unsigned integer field within [lo, hi].
bool uint_in(const Number& n, std::uint64_t lo, std::uint64_t hi, std::uint64_t* v) {
  if (n.negative || n.overflow || n.int_value < lo || n.int_value > hi) return false;
  *v = n.int_value;
  return true;
}

HapticDecodeResult validate(const Parsed& p, HapticCommand* out) {
  for (int f : {kV, kType, kSeq, kLevel, kTtl}) {
    if (!p.seen[f]) return fail(HapticDecodeError::missing_field, f);
  }
  if (p.num[kV].negative || p.num[kV].int_value != 1) return fail(HapticDecodeError::bad_version, kV);
  if (std::strcmp(p.str[kType], "haptic") != 0) return fail(HapticDecodeError::bad_type, kType);
  HapticCommand c;
  std::uint64_t v = 0;
  if (!uint_in(p.num[kSeq], 0, UINT32_MAX, &v)) return fail(HapticDecodeError::out_of_range, kSeq);
  c.seq = static_cast<std::uint32_t>(v);
  if (!uint_in(p.num[kLevel], 0, kMaxHapticLevel, &v)) return fail(HapticDecodeError::out_of_range, kLevel);
  c.level = static_cast<int>(v);
  if (!uint_in(p.num[kTtl], 1, kMaxHapticTtl_ms, &v)) return fail(HapticDecodeError::out_of_range, kTtl);
  c.ttl_ms = static_cast<std::uint32_t>(v);
  if (p.seen[kPattern]) {
    const char* s = p.str[kPattern];
    if (std::strcmp(s, "off") == 0)
      c.pattern = HapticPatternKind::off;
    else if (std::strcmp(s, "pulse") == 0)
      c.pattern = HapticPatternKind::pulse;
    else if (std::strcmp(s, "continuous") == 0)
      c.pattern = HapticPatternKind::continuous;
    else
      return fail(HapticDecodeError::bad_pattern, kPattern);
  }
  if (p.seen[kIntensity]) {
    const double x = p.num[kIntensity].value;
    if (!std::isfinite(x) || x < 0.0 || x > 1.0) return fail(HapticDecodeError::out_of_range, kIntensity);
    c.intensity = x;
  }
  if (p.seen[kPeriod]) {
    if (!uint_in(p.num[kPeriod], kMinPulsePeriod_ms, kMaxPulsePeriod_ms, &v)) {
      return fail(HapticDecodeError::out_of_range, kPeriod);
    }
    c.period_ms = static_cast<std::uint32_t>(v);
  }
  if (c.level > 0) {
    if (!p.seen[kPattern]) return fail(HapticDecodeError::missing_field, kPattern);
    if (!p.seen[kIntensity]) return fail(HapticDecodeError::missing_field, kIntensity);
    if (c.pattern == HapticPatternKind::pulse && !p.seen[kPeriod]) {
      return fail(HapticDecodeError::missing_field, kPeriod);
    }
  }
  *out = c;
  return {};
}

}  // namespace

const char* to_string(HapticPatternKind p) {
  switch (p) {
    case HapticPatternKind::off:
      return "off";
    case HapticPatternKind::pulse:
      return "pulse";
    case HapticPatternKind::continuous:
      return "continuous";
  }
  return "off";
}

const char* to_string(HapticDecodeError e) {
  switch (e) {
    case HapticDecodeError::none:
      return "none";
    case HapticDecodeError::too_long:
      return "too_long";
    case HapticDecodeError::syntax:
      return "syntax";
    case HapticDecodeError::not_object:
      return "not_object";
    case HapticDecodeError::too_deep:
      return "too_deep";
    case HapticDecodeError::duplicate_key:
      return "duplicate_key";
    case HapticDecodeError::missing_field:
      return "missing_field";
    case HapticDecodeError::wrong_type:
      return "wrong_type";
    case HapticDecodeError::out_of_range:
      return "out_of_range";
    case HapticDecodeError::bad_version:
      return "bad_version";
    case HapticDecodeError::bad_type:
      return "bad_type";
    case HapticDecodeError::bad_pattern:
      return "bad_pattern";
  }
  return "unknown";
}

HapticDecodeResult decode_haptic(const char* data, std::size_t len, HapticCommand* out) {
  if (data == nullptr || out == nullptr) return fail(HapticDecodeError::syntax);
  if (len > kMaxHapticCommandBytes) return fail(HapticDecodeError::too_long);
  Reader r(data, len);
  Parsed p;
  const HapticDecodeResult res = parse_object(r, p);
  if (!res.ok()) return res;
  return validate(p, out);
}

}  // namespace g2u::fw
