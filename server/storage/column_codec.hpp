// Compact column-block codec for the numeric streams: one block = N rows of typed columns, each
// column delta/XOR coded into its own byte range so a query decodes only the columns it reads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace g2u::storage {

/// How one column is coded.
enum class ColType : std::uint8_t {
  i64,        ///< integer, zigzag varint of the difference to the previous row (exact)
  f64,        ///< double, XOR with the previous row's bits, significant bytes only (exact)
  quantized,  ///< double rounded to a multiple of `resolution`, delta varint (lossy by design;
              ///< NaN/inf survive as NaN; |x| beyond 2^50 resolutions is clamped)
  text,       ///< short string, stored only when it differs from the previous row's
};

struct ColSpec {
  const char* name;  ///< column name (CSV header)
  ColType type;
  double resolution = 0.0;  ///< quantized only: the step, in the column's unit
};

/// Varint helpers (LEB128, unsigned) and zigzag for signed.
void put_varint(std::string& out, std::uint64_t v);
/// Reads a varint at p (advancing it); returns false when truncated or too long.
bool get_varint(const char*& p, const char* end, std::uint64_t& v);
inline std::uint64_t zigzag(std::int64_t v) {
  return (static_cast<std::uint64_t>(v) << 1) ^ static_cast<std::uint64_t>(v >> 63);
}
inline std::int64_t unzigzag(std::uint64_t u) {
  return static_cast<std::int64_t>(u >> 1) ^ -static_cast<std::int64_t>(u & 1);
}

/// Builds one block row by row: set every column of a row (in any order), then end_row().
class ColumnEncoder {
 public:
  explicit ColumnEncoder(std::span<const ColSpec> cols);
  void set_i64(std::size_t col, std::int64_t v);
  void set_f64(std::size_t col, double v);  ///< f64 or quantized columns
  void set_text(std::size_t col, std::string_view v);
  void end_row();
  std::size_t rows() const { return rows_; }
  /// The block bytes; the encoder is then empty (the next block starts from zero state).
  std::string finish();
  /// The block bytes of the rows so far, the encoder unchanged (more rows may follow).
  std::string snapshot() const;

 private:
  struct Col {
    ColSpec spec;
    std::string bytes;
    std::uint64_t prev_bits = 0;  // i64 value, f64 bits or quantized integer
    std::string prev_text;
    bool first = true;
  };
  std::vector<Col> cols_;
  std::size_t rows_ = 0;
};

/// Where each column lies in a block, from its header (the first bytes of the block).
struct BlockLayout {
  std::size_t rows = 0;
  std::vector<std::size_t> offset, size;  ///< per column, bytes from the block start
};
/// Parses the header from a prefix of the block; nullopt when the prefix is too short.
std::optional<BlockLayout> parse_layout(std::string_view prefix, std::size_t ncols);
/// A block holding only the listed columns' bytes (the others empty), for ColumnDecoder.
std::string sparse_block(const BlockLayout& layout, const std::vector<std::string>& column_bytes);

/// Reads a block: rows() and any column decoded on demand. Throws std::runtime_error on a
/// malformed block (never reads past it).
class ColumnDecoder {
 public:
  ColumnDecoder(std::span<const ColSpec> cols, std::string_view block);
  std::size_t rows() const { return rows_; }
  /// Appends the column's values to out (i64 columns converted to double).
  void read_f64(std::size_t col, std::vector<double>& out) const;
  void read_i64(std::size_t col, std::vector<std::int64_t>& out) const;
  void read_text(std::size_t col, std::vector<std::string>& out) const;

 private:
  void check_rows(std::size_t col) const;  ///< throws when the column cannot hold rows() values

  std::span<const ColSpec> cols_;
  std::vector<std::string_view> ranges_;
  std::size_t rows_ = 0;
};

}  // namespace g2u::storage
