// Lossless codec of the recorded pipeline inputs.
#include "storage/input_codec.hpp"

#include <zlib.h>

#include <stdexcept>

#include "storage/column_codec.hpp"

namespace g2u::storage {
namespace {

// Item header byte: kind in bits 0-1, mode in bits 2-3.
enum Mode : std::uint8_t {
  kRaw = 0,          // varint length + bytes
  kXorPrev = 1,      // same length as the previous payload of this kind: bytes XOR previous
  kTemplateOld = 2,  // datagram: varint template id, then the numbers
  kTemplateNew = 3,  // datagram: varint literal count, literals, then the numbers
};

constexpr std::size_t kMaxDigits = 18;  // fits a uint64 below 10^18

using Number = NumberToken;

bool is_digit(char c) { return c >= '0' && c <= '9'; }

std::uint32_t shape_of(const Number& n) {
  return n.int_digits | (n.frac_digits << 5) | ((n.negative && n.mantissa == 0) ? 1u << 10 : 0u);
}

std::int64_t value_of(const Number& n) {
  return n.negative ? -static_cast<std::int64_t>(n.mantissa) : static_cast<std::int64_t>(n.mantissa);
}

// Tries to read a number token "-?D+(.D+)?" at s[i]; on success sets n and the token end.
bool read_number(std::string_view s, std::size_t i, Number& n, std::size_t& end) {
  std::size_t j = i;
  n = Number{};
  if (s[j] == '-') {
    n.negative = true;
    ++j;
  }
  if (j >= s.size() || !is_digit(s[j])) return false;
  const std::size_t int_start = j;
  while (j < s.size() && is_digit(s[j])) ++j;
  n.int_digits = static_cast<std::uint32_t>(j - int_start);
  std::size_t frac_start = j;
  if (j + 1 < s.size() && s[j] == '.' && is_digit(s[j + 1])) {
    frac_start = ++j;
    while (j < s.size() && is_digit(s[j])) ++j;
    n.frac_digits = static_cast<std::uint32_t>(j - frac_start);
  }
  end = j;
  if (n.int_digits + n.frac_digits > kMaxDigits) return false;
  for (std::size_t k = int_start; k < j; ++k) {
    if (k == int_start + n.int_digits) continue;  // the '.'
    n.mantissa = n.mantissa * 10 + static_cast<std::uint64_t>(s[k] - '0');
  }
  return true;
}

// Splits s into literals and numbers: literals.size() == numbers.size() + 1.
void tokenize(std::string_view s, std::vector<std::string_view>& literals, std::vector<Number>& numbers) {
  literals.clear();
  numbers.clear();
  std::size_t lit_start = 0;
  std::size_t i = 0;
  while (i < s.size()) {
    const bool may_start = is_digit(s[i]) || (s[i] == '-' && i + 1 < s.size() && is_digit(s[i + 1]));
    if (!may_start) {
      ++i;
      continue;
    }
    Number n;
    std::size_t end = i;
    if (read_number(s, i, n, end)) {
      literals.push_back(s.substr(lit_start, i - lit_start));
      numbers.push_back(n);
      lit_start = end;
    }
    i = end;  // a run too long to be a number stays in the literal, whole
  }
  literals.push_back(s.substr(lit_start));
}

std::string template_key(const std::vector<std::string_view>& literals) {
  std::string key;
  for (std::string_view l : literals) {
    put_varint(key, l.size());
    key.append(l);
  }
  return key;
}

void put_number(std::string& out, const Number& n, InputCodecState::Slot& prev) {
  const std::uint32_t shape = shape_of(n);
  const std::int64_t v = value_of(n);
  const bool changed = shape != prev.shape;
  put_varint(out, (zigzag(v - prev.value) << 1) | (changed ? 1u : 0u));
  if (changed) put_varint(out, shape);
  prev.value = v;
  prev.shape = shape;
}

void append_number(std::string& out, const InputCodecState::Slot& s) {
  const std::uint32_t int_digits = s.shape & 31u;
  const std::uint32_t frac_digits = (s.shape >> 5) & 31u;
  const bool negzero = (s.shape >> 10) & 1u;
  if (s.value < 0 || negzero) out.push_back('-');
  std::uint64_t m = s.value < 0 ? static_cast<std::uint64_t>(-s.value) : static_cast<std::uint64_t>(s.value);
  char digits[40];
  const std::uint32_t total = int_digits + frac_digits;
  for (std::uint32_t k = total; k-- > 0;) {
    digits[k] = static_cast<char>('0' + m % 10);
    m /= 10;
  }
  out.append(digits, int_digits);
  if (frac_digits > 0) {
    out.push_back('.');
    out.append(digits + int_digits, frac_digits);
  }
}

[[noreturn]] void malformed(const char* what) {
  throw std::runtime_error(std::string("malformed input chunk: ") + what);
}

struct Reader {
  const char* p;
  const char* end;
  std::uint64_t varint() {
    std::uint64_t v = 0;
    if (!get_varint(p, end, v)) malformed("varint");
    return v;
  }
  std::string_view bytes(std::uint64_t n) {
    if (n > static_cast<std::uint64_t>(end - p)) malformed("length");
    std::string_view s(p, n);
    p += n;
    return s;
  }
};

}  // namespace

const char* to_string(InputKind k) {
  switch (k) {
    case InputKind::glove_datagram:
      return "glove_datagram";
    case InputKind::telemetry:
      return "telemetry";
    case InputKind::tick:
      return "tick";
    case InputKind::operator_input:
      return "operator_input";
  }
  return "unknown";
}

void InputEncoder::add(InputKind kind, TimeUs now_us, std::string_view payload) {
  const auto k = static_cast<std::uint8_t>(static_cast<std::uint8_t>(kind) & 3u);
  const std::size_t header_pos = raw_.size();
  raw_.push_back(0);
  put_varint(raw_, zigzag(static_cast<std::int64_t>(static_cast<std::uint64_t>(now_us) -
                                                    static_cast<std::uint64_t>(st_.prev_now_us))));
  st_.prev_now_us = now_us;
  ++items_;
  std::uint8_t mode = kRaw;
  if (kind == InputKind::glove_datagram) {
    mode = add_datagram(payload);
  } else {
    std::string& prev = st_.prev_payload[k];
    if (!payload.empty() && payload.size() == prev.size()) {
      mode = kXorPrev;
      for (std::size_t i = 0; i < payload.size(); ++i)
        raw_.push_back(static_cast<char>(payload[i] ^ prev[i]));
    } else {
      put_varint(raw_, payload.size());
      raw_.append(payload);
    }
    prev.assign(payload);
  }
  raw_[header_pos] = static_cast<char>(k | (mode << 2));
}

std::uint8_t InputEncoder::add_datagram(std::string_view payload) {
  tokenize(payload, literals_, numbers_);
  const std::string key = template_key(literals_);
  const auto it = template_ids_.find(key);
  std::size_t id = 0;
  std::uint8_t mode = kTemplateOld;
  if (it != template_ids_.end()) {
    id = it->second;
    put_varint(raw_, id);
  } else if (st_.templates.size() < kMaxTemplates) {
    mode = kTemplateNew;
    id = st_.templates.size();
    InputCodecState::Template t;
    put_varint(raw_, literals_.size());
    for (std::string_view l : literals_) {
      put_varint(raw_, l.size());
      raw_.append(l);
      t.literals.emplace_back(l);
    }
    t.slots.resize(numbers_.size());
    st_.templates.push_back(std::move(t));
    template_ids_.emplace(key, id);
  } else {
    put_varint(raw_, payload.size());
    raw_.append(payload);
    return kRaw;
  }
  auto& slots = st_.templates[id].slots;
  for (std::size_t i = 0; i < numbers_.size(); ++i) put_number(raw_, numbers_[i], slots[i]);
  return mode;
}

std::string InputEncoder::finish_chunk(std::size_t& raw_size) {
  raw_size = raw_.size();
  if (raw_.empty()) return {};
  std::string z = deflate_bytes(raw_, 6);
  raw_.clear();
  items_ = 0;
  return z;
}

void InputDecoder::decode_chunk(std::string_view chunk, std::size_t raw_size, std::vector<InputRow>& out) {
  const std::string raw = inflate_bytes(chunk, raw_size);
  Reader r{raw.data(), raw.data() + raw.size()};
  while (r.p < r.end) {
    const auto header = static_cast<std::uint8_t>(*r.p++);
    const auto k = static_cast<std::uint8_t>(header & 3u);
    const auto mode = static_cast<std::uint8_t>((header >> 2) & 3u);
    InputRow row;
    row.kind = static_cast<InputKind>(k);
    st_.prev_now_us = static_cast<TimeUs>(static_cast<std::uint64_t>(st_.prev_now_us) +
                                          static_cast<std::uint64_t>(unzigzag(r.varint())));
    row.now_us = st_.prev_now_us;
    if (mode == kRaw) {
      row.payload = std::string(r.bytes(r.varint()));
    } else if (mode == kXorPrev) {
      const std::string& prev = st_.prev_payload[k];
      const std::string_view x = r.bytes(prev.size());
      row.payload.resize(prev.size());
      for (std::size_t i = 0; i < prev.size(); ++i) row.payload[i] = static_cast<char>(x[i] ^ prev[i]);
    } else {
      std::size_t id = 0;
      if (mode == kTemplateNew) {
        InputCodecState::Template t;
        const std::uint64_t n = r.varint();
        if (n == 0 || n > raw.size()) malformed("literal count");
        for (std::uint64_t i = 0; i < n; ++i) t.literals.emplace_back(r.bytes(r.varint()));
        t.slots.resize(n - 1);
        id = st_.templates.size();
        st_.templates.push_back(std::move(t));
      } else {
        id = r.varint();
        if (id >= st_.templates.size()) malformed("template id");
      }
      InputCodecState::Template& t = st_.templates[id];
      row.payload = t.literals[0];
      for (std::size_t i = 0; i < t.slots.size(); ++i) {
        InputCodecState::Slot& s = t.slots[i];
        const std::uint64_t u = r.varint();
        // Wrapping addition: a damaged chunk's deltas may overflow (signed overflow is UB; the
        // encoder's values, at most 18 digits, never come near).
        s.value = static_cast<std::int64_t>(static_cast<std::uint64_t>(s.value) +
                                            static_cast<std::uint64_t>(unzigzag(u >> 1)));
        if (u & 1u) s.shape = static_cast<std::uint32_t>(r.varint());
        if ((s.shape & 31u) + ((s.shape >> 5) & 31u) > 36u) malformed("number shape");
        append_number(row.payload, s);
        row.payload += t.literals[i + 1];
      }
    }
    if (row.kind != InputKind::glove_datagram) st_.prev_payload[k] = row.payload;
    out.push_back(std::move(row));
  }
}

std::string deflate_bytes(std::string_view raw, int level) {
  z_stream zs{};
  if (deflateInit2(&zs, level, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
    throw std::runtime_error("deflateInit2 failed");
  }
  std::string out(deflateBound(&zs, static_cast<uLong>(raw.size())), '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(raw.data()));
  zs.avail_in = static_cast<uInt>(raw.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  const int rc = deflate(&zs, Z_FINISH);
  out.resize(zs.total_out);
  deflateEnd(&zs);
  if (rc != Z_STREAM_END) throw std::runtime_error("deflate failed");
  return out;
}

std::string inflate_bytes(std::string_view z, std::size_t raw_size) {
  z_stream zs{};
  if (inflateInit2(&zs, -15) != Z_OK) throw std::runtime_error("inflateInit2 failed");
  std::string out(raw_size, '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(z.data()));
  zs.avail_in = static_cast<uInt>(z.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  const int rc = inflate(&zs, Z_FINISH);
  const bool ok = rc == Z_STREAM_END && zs.total_out == raw_size;
  inflateEnd(&zs);
  if (!ok) throw std::runtime_error("malformed input chunk: inflate failed");
  return out;
}

}  // namespace g2u::storage
