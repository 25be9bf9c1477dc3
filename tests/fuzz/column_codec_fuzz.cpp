// Fuzz target: the recorder's column blocks (storage/column_codec.hpp) as the review queries read
// them back from a damaged database. The first input byte picks the stream whose column layout
// decodes the block (storage/streams.hpp); the rest is the block.
//
// Checks: a damaged block throws std::runtime_error or decodes, never reads outside itself; every
// column of a decoded block gives exactly rows() values; parse_layout() agrees with the decoder
// and a sparse block of one column (what the series query builds) decodes that column to the same
// values; the decoded values encoded again decode to themselves (exact for i64, f64 and text; for
// quantized columns once re-quantized); the command and haptic row readers accept what decodes.
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzz/fuzz_check.hpp"
#include "storage/column_codec.hpp"
#include "storage/streams.hpp"

namespace {

using g2u::fuzz::check;
namespace st = g2u::storage;

struct Column {
  std::vector<double> f64;
  std::vector<std::int64_t> i64;
  std::vector<std::string> text;
};

std::vector<Column> read_all(const st::ColumnDecoder& d, std::span<const st::ColSpec> cols) {
  std::vector<Column> out(cols.size());
  for (std::size_t c = 0; c < cols.size(); ++c) {
    if (cols[c].type == st::ColType::text) {
      d.read_text(c, out[c].text);
      check(out[c].text.size() == d.rows(), "text column %zu: %zu values for %zu rows", c, out[c].text.size(),
            d.rows());
    } else {
      d.read_f64(c, out[c].f64);
      check(out[c].f64.size() == d.rows(), "column %zu: %zu values for %zu rows", c, out[c].f64.size(),
            d.rows());
      if (cols[c].type == st::ColType::i64) {
        d.read_i64(c, out[c].i64);
        check(out[c].i64.size() == d.rows(), "i64 column %zu: %zu values", c, out[c].i64.size());
      }
    }
  }
  return out;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

std::string encode(std::span<const st::ColSpec> cols, const std::vector<Column>& v, std::size_t rows) {
  st::ColumnEncoder e(cols);
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols.size(); ++c) {
      if (cols[c].type == st::ColType::text)
        e.set_text(c, v[c].text[r]);
      else if (cols[c].type == st::ColType::i64)
        e.set_i64(c, v[c].i64[r]);
      else
        e.set_f64(c, v[c].f64[r]);
    }
    e.end_row();
  }
  return e.finish();
}

void check_block(std::span<const st::ColSpec> cols, std::string_view block, st::Stream stream) {
  std::optional<st::ColumnDecoder> decoded;
  std::vector<Column> values;
  try {
    decoded.emplace(cols, block);
    values = read_all(*decoded, cols);
  } catch (const std::runtime_error&) {
    return;  // a malformed block: refused, as documented
  }
  const st::ColumnDecoder& d = *decoded;

  // The layout the series query reads from the header alone, and a sparse block of each column.
  const std::optional<st::BlockLayout> layout = st::parse_layout(block, cols.size());
  check(layout.has_value() && layout->rows == d.rows(), "parse_layout disagrees with the decoder");
  for (std::size_t c = 0; c < cols.size(); ++c) {
    check(layout->offset[c] + layout->size[c] <= block.size(), "column %zu lies outside the block", c);
    std::vector<std::string> bytes(cols.size());
    bytes[c] = std::string(block.substr(layout->offset[c], layout->size[c]));
    const std::string sparse_bytes = st::sparse_block(*layout, bytes);  // the decoder views it
    const st::ColumnDecoder sparse(cols, sparse_bytes);
    Column one;
    if (cols[c].type == st::ColType::text) {
      sparse.read_text(c, one.text);
      check(one.text == values[c].text, "sparse text column %zu differs", c);
    } else {
      sparse.read_f64(c, one.f64);
      check(same_bits(one.f64, values[c].f64), "sparse column %zu differs", c);
    }
  }

  // Encoded again, the values decode to themselves (quantized columns after one re-quantization).
  const std::string again = encode(cols, values, d.rows());
  const st::ColumnDecoder d2(cols, again);
  check(d2.rows() == d.rows(), "re-encoded rows %zu != %zu", d2.rows(), d.rows());
  const std::vector<Column> values2 = read_all(d2, cols);
  const std::vector<Column> values3 =
      read_all(st::ColumnDecoder(cols, encode(cols, values2, d2.rows())), cols);
  for (std::size_t c = 0; c < cols.size(); ++c) {
    const bool exact = cols[c].type != st::ColType::quantized;
    const std::vector<Column>& ref = exact ? values : values2;
    const std::vector<Column>& got = exact ? values2 : values3;
    check(got[c].text == ref[c].text && got[c].i64 == ref[c].i64 && same_bits(got[c].f64, ref[c].f64),
          "column %zu (%s) does not survive re-encoding", c, cols[c].name);
  }

  if (stream == st::Stream::command) {
    std::vector<st::CommandRow> rows;
    st::decode_commands(d, rows);
    check(rows.size() == d.rows(), "%zu command rows of %zu", rows.size(), d.rows());
  } else if (stream == st::Stream::haptic) {
    std::vector<st::HapticRow> rows;
    st::decode_haptics(d, rows);
    check(rows.size() == d.rows(), "%zu haptic rows of %zu", rows.size(), d.rows());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  constexpr st::Stream kStreams[] = {st::Stream::estimate, st::Stream::command, st::Stream::telemetry,
                                     st::Stream::haptic};
  const st::Stream stream = kStreams[data[0] % 4];
  const std::span<const st::ColSpec> cols = st::columns_of(stream);
  const std::string_view block = g2u::fuzz::as_text(data + 1, size - 1);
  check_block(cols, block, stream);
  return 0;
}
