// Compact column-block codec for the numeric streams.
#include "storage/column_codec.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace g2u::storage {
namespace {

constexpr std::uint8_t kBlockVersion = 1;
// Quantized values are clamped to +-2^50 steps; NaN gets a code outside that range.
constexpr std::int64_t kQuantLimit = std::int64_t{1} << 50;
constexpr std::int64_t kQuantNaN = std::int64_t{1} << 52;

std::int64_t quantize(double v, double resolution) {
  if (!std::isfinite(v)) return kQuantNaN;
  const double q = std::round(v / resolution);
  if (q > static_cast<double>(kQuantLimit)) return kQuantLimit;
  if (q < -static_cast<double>(kQuantLimit)) return -kQuantLimit;
  return static_cast<std::int64_t>(q);
}

double dequantize(std::int64_t q, double resolution) {
  if (q == kQuantNaN) return std::nan("");
  return static_cast<double>(q) * resolution;
}

[[noreturn]] void malformed(const char* what) {
  throw std::runtime_error(std::string("malformed column block: ") + what);
}

}  // namespace

void put_varint(std::string& out, std::uint64_t v) {
  while (v >= 0x80) {
    out.push_back(static_cast<char>((v & 0x7f) | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<char>(v));
}

bool get_varint(const char*& p, const char* end, std::uint64_t& v) {
  if (p < end && (static_cast<std::uint8_t>(*p) & 0x80) == 0) {
    v = static_cast<std::uint8_t>(*p++);
    return true;
  }
  v = 0;
  for (int shift = 0; shift < 64 && p < end; shift += 7) {
    const auto b = static_cast<std::uint8_t>(*p++);
    v |= static_cast<std::uint64_t>(b & 0x7f) << shift;
    if ((b & 0x80) == 0) return true;
  }
  return false;
}

ColumnEncoder::ColumnEncoder(std::span<const ColSpec> cols) {
  cols_.reserve(cols.size());
  for (const ColSpec& s : cols) cols_.push_back(Col{s, {}, 0, {}, true});
}

void ColumnEncoder::set_i64(std::size_t col, std::int64_t v) {
  Col& c = cols_[col];
  const auto prev = static_cast<std::int64_t>(c.prev_bits);
  put_varint(c.bytes, zigzag(static_cast<std::int64_t>(static_cast<std::uint64_t>(v) -
                                                       static_cast<std::uint64_t>(prev))));
  c.prev_bits = static_cast<std::uint64_t>(v);
}

void ColumnEncoder::set_f64(std::size_t col, double v) {
  Col& c = cols_[col];
  if (c.spec.type == ColType::i64) {
    set_i64(col, static_cast<std::int64_t>(v));
    return;
  }
  if (c.spec.type == ColType::quantized) {
    const std::int64_t q = quantize(v, c.spec.resolution);
    const auto prev = static_cast<std::int64_t>(c.prev_bits);
    put_varint(c.bytes, zigzag(q - prev));
    c.prev_bits = static_cast<std::uint64_t>(q);
    return;
  }
  // f64: XOR with the previous bits; a header byte with the count of significant bytes (0..8),
  // then those bytes, most significant first (leading zero bytes are what similar values share).
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(v);
  const std::uint64_t x = bits ^ c.prev_bits;
  c.prev_bits = bits;
  const int n = x == 0 ? 0 : 8 - std::countl_zero(x) / 8;
  c.bytes.push_back(static_cast<char>(n));
  for (int i = n - 1; i >= 0; --i) c.bytes.push_back(static_cast<char>((x >> (8 * i)) & 0xff));
}

void ColumnEncoder::set_text(std::size_t col, std::string_view v) {
  Col& c = cols_[col];
  if (!c.first && v == c.prev_text) {
    put_varint(c.bytes, 0);
    return;
  }
  put_varint(c.bytes, v.size() + 1);
  c.bytes.append(v);
  c.prev_text = std::string(v);
  c.first = false;
}

void ColumnEncoder::end_row() { ++rows_; }

std::string ColumnEncoder::snapshot() const {
  std::string out;
  std::size_t total = 16;
  for (const Col& c : cols_) total += c.bytes.size() + 4;
  out.reserve(total);
  out.push_back(static_cast<char>(kBlockVersion));
  put_varint(out, rows_);
  put_varint(out, cols_.size());
  for (const Col& c : cols_) put_varint(out, c.bytes.size());
  for (const Col& c : cols_) out += c.bytes;
  return out;
}

std::string ColumnEncoder::finish() {
  std::string out = snapshot();
  for (Col& c : cols_) {
    c.bytes.clear();
    c.prev_bits = 0;
    c.prev_text.clear();
    c.first = true;
  }
  rows_ = 0;
  return out;
}

std::optional<BlockLayout> parse_layout(std::string_view prefix, std::size_t ncols) {
  const char* p = prefix.data();
  const char* end = p + prefix.size();
  if (p == end) return std::nullopt;
  if (static_cast<std::uint8_t>(*p) != kBlockVersion) malformed("version");
  ++p;
  std::uint64_t rows = 0, n = 0;
  if (!get_varint(p, end, rows) || !get_varint(p, end, n)) return std::nullopt;
  if (n != ncols) malformed("column count");
  BlockLayout l;
  l.rows = rows;
  for (std::size_t c = 0; c < ncols; ++c) {
    std::uint64_t s = 0;
    if (!get_varint(p, end, s)) return std::nullopt;
    l.size.push_back(s);
  }
  std::size_t at = static_cast<std::size_t>(p - prefix.data());
  for (std::size_t s : l.size) {
    l.offset.push_back(at);
    at += s;
  }
  return l;
}

std::string sparse_block(const BlockLayout& layout, const std::vector<std::string>& column_bytes) {
  std::string out;
  out.push_back(static_cast<char>(kBlockVersion));
  put_varint(out, layout.rows);
  put_varint(out, column_bytes.size());
  for (const std::string& b : column_bytes) put_varint(out, b.size());
  for (const std::string& b : column_bytes) out += b;
  return out;
}

ColumnDecoder::ColumnDecoder(std::span<const ColSpec> cols, std::string_view block) : cols_(cols) {
  const char* p = block.data();
  const char* end = p + block.size();
  if (p == end || static_cast<std::uint8_t>(*p) != kBlockVersion) malformed("version");
  ++p;
  std::uint64_t rows = 0, ncols = 0;
  if (!get_varint(p, end, rows) || !get_varint(p, end, ncols)) malformed("header");
  if (ncols != cols.size()) malformed("column count");
  std::vector<std::uint64_t> sizes(ncols);
  for (auto& s : sizes) {
    if (!get_varint(p, end, s)) malformed("sizes");
  }
  for (std::uint64_t s : sizes) {
    if (s > static_cast<std::uint64_t>(end - p)) malformed("column size");
    ranges_.emplace_back(p, s);
    p += s;
  }
  rows_ = rows;
}

// Every coding spends at least one byte per row, so a column shorter than the row count is
// damaged: refused before the readers reserve space for rows a damaged header claims (a petabyte).
// (The check is here, not in the constructor: a sparse block leaves the unread columns empty.)
void ColumnDecoder::check_rows(std::size_t col) const {
  if (rows_ > ranges_[col].size()) malformed("row count beyond the column's bytes");
}

void ColumnDecoder::read_i64(std::size_t col, std::vector<std::int64_t>& out) const {
  check_rows(col);
  const char* p = ranges_[col].data();
  const char* end = p + ranges_[col].size();
  std::uint64_t prev = 0;
  out.reserve(out.size() + rows_);
  for (std::size_t i = 0; i < rows_; ++i) {
    std::uint64_t u = 0;
    if (!get_varint(p, end, u)) malformed("i64");
    prev += static_cast<std::uint64_t>(unzigzag(u));
    out.push_back(static_cast<std::int64_t>(prev));
  }
}

void ColumnDecoder::read_f64(std::size_t col, std::vector<double>& out) const {
  const ColSpec& spec = cols_[col];
  if (spec.type == ColType::text) malformed("text column read as number");
  check_rows(col);
  if (spec.type == ColType::i64 || spec.type == ColType::quantized) {
    const char* p = ranges_[col].data();
    const char* end = p + ranges_[col].size();
    const bool quantized = spec.type == ColType::quantized;
    std::uint64_t prev = 0;
    const std::size_t base = out.size();
    out.resize(base + rows_);
    for (std::size_t i = 0; i < rows_; ++i) {
      std::uint64_t u = 0;
      if (!get_varint(p, end, u)) malformed("i64");
      prev += static_cast<std::uint64_t>(unzigzag(u));
      const auto q = static_cast<std::int64_t>(prev);
      out[base + i] = quantized ? dequantize(q, spec.resolution) : static_cast<double>(q);
    }
    return;
  }
  const char* p = ranges_[col].data();
  const char* end = p + ranges_[col].size();
  std::uint64_t prev = 0;
  for (std::size_t i = 0; i < rows_; ++i) {
    if (p >= end) malformed("f64");
    const int n = static_cast<std::uint8_t>(*p++);
    if (n > 8 || n > end - p) malformed("f64 length");
    std::uint64_t x = 0;
    for (int k = 0; k < n; ++k) x = (x << 8) | static_cast<std::uint8_t>(*p++);
    prev ^= x;
    out.push_back(std::bit_cast<double>(prev));
  }
}

void ColumnDecoder::read_text(std::size_t col, std::vector<std::string>& out) const {
  check_rows(col);
  const char* p = ranges_[col].data();
  const char* end = p + ranges_[col].size();
  std::string prev;
  for (std::size_t i = 0; i < rows_; ++i) {
    std::uint64_t n = 0;
    if (!get_varint(p, end, n)) malformed("text");
    if (n > 0) {
      if (n - 1 > static_cast<std::uint64_t>(end - p)) malformed("text length");
      prev.assign(p, n - 1);
      p += n - 1;
    }
    out.push_back(prev);
  }
}

}  // namespace g2u::storage
