// Codecs of the session store: column blocks, the lossless input codec, telemetry packing.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <random>

#include "storage/column_codec.hpp"
#include "storage/input_codec.hpp"
#include "storage/storage_test_util.hpp"
#include "storage/telemetry_pack.hpp"

namespace g2u::storage {
namespace {

const ColSpec kCols[] = {
    {"t_us", ColType::i64}, {"x", ColType::f64}, {"q", ColType::quantized, 1e-3}, {"s", ColType::text}};

TEST(ColumnCodec, ExactColumnsRoundTripAndQuantizedStaysWithinHalfAStep) {
  std::mt19937_64 rng(7);
  ColumnEncoder e(kCols);
  std::vector<std::int64_t> t;
  std::vector<double> x, q;
  std::vector<std::string> s;
  const double specials[] = {0.0,          -0.0,  std::numeric_limits<double>::infinity(),
                             std::nan(""), 1e308, -5e-324};
  for (int i = 0; i < 1000; ++i) {
    t.push_back(i % 97 == 0 ? std::numeric_limits<std::int64_t>::min() + i
                            : static_cast<std::int64_t>(rng()));
    x.push_back(i < 6 ? specials[i] : std::bit_cast<double>(rng() & 0x7fefffffffffffffULL));
    q.push_back(std::uniform_real_distribution<double>(-1e6, 1e6)(rng));
    s.push_back(i % 10 == 0 ? "MODE" + std::to_string(i) : s.empty() ? "" : s.back());
    e.set_i64(0, t.back());
    e.set_f64(1, x.back());
    e.set_f64(2, q.back());
    e.set_text(3, s.back());
    e.end_row();
  }
  const std::string block = e.finish();
  ColumnDecoder d(kCols, block);
  ASSERT_EQ(d.rows(), 1000u);
  std::vector<std::int64_t> t2;
  std::vector<double> x2, q2;
  std::vector<std::string> s2;
  d.read_i64(0, t2);
  d.read_f64(1, x2);
  d.read_f64(2, q2);
  d.read_text(3, s2);
  EXPECT_EQ(t2, t);
  EXPECT_EQ(s2, s);
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(x2[i]), std::bit_cast<std::uint64_t>(x[i])) << i;
    EXPECT_LE(std::fabs(q2[i] - q[i]), 0.5e-3 + 1e-9) << i;
  }
}

TEST(ColumnCodec, QuantizedKeepsNaNAndTruncatedBlocksAreRefused) {
  ColumnEncoder e(kCols);
  e.set_i64(0, 1);
  e.set_f64(1, 1.0);
  e.set_f64(2, std::nan(""));
  e.set_text(3, "a");
  e.end_row();
  const std::string block = e.finish();
  std::vector<double> q;
  ColumnDecoder(kCols, block).read_f64(2, q);
  ASSERT_EQ(q.size(), 1u);
  EXPECT_TRUE(std::isnan(q[0]));
  for (std::size_t cut = 0; cut < block.size(); ++cut) {
    EXPECT_ANY_THROW({
      ColumnDecoder d(kCols, block.substr(0, cut));
      std::vector<std::string> s;
      d.read_text(3, s);
    }) << cut;
  }
}

// Encodes items in chunks of `chunk` and decodes them back.
std::vector<InputRow> round_trip(const std::vector<InputRow>& rows, std::size_t chunk,
                                 std::size_t* bytes = nullptr) {
  InputEncoder enc;
  InputDecoder dec;
  std::vector<InputRow> out;
  std::size_t total = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    enc.add(rows[i].kind, rows[i].now_us, rows[i].payload);
    if ((i + 1) % chunk == 0 || i + 1 == rows.size()) {
      std::size_t raw = 0;
      const std::string z = enc.finish_chunk(raw);
      total += z.size();
      dec.decode_chunk(z, raw, out);
    }
  }
  if (bytes) *bytes = total;
  return out;
}

void expect_identical(const std::vector<InputRow>& a, const std::vector<InputRow>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].kind, b[i].kind) << i;
    ASSERT_EQ(a[i].now_us, b[i].now_us) << i;
    ASSERT_EQ(a[i].payload, b[i].payload) << i;
  }
}

TEST(InputCodec, FirmwareDatagramsRoundTripBitIdenticalAndCompressWell) {
  test::DatagramMaker maker(3);
  std::vector<InputRow> rows;
  std::size_t raw_total = 0;
  for (std::uint32_t i = 0; i < 4000; ++i) {
    const std::uint64_t t_us = 1'000'000 + 5000ull * i;
    rows.push_back({InputKind::glove_datagram, static_cast<TimeUs>(t_us + 300 + i % 7), maker.next(i, t_us)});
    raw_total += rows.back().payload.size();
    if (i % 4 == 0) rows.push_back({InputKind::tick, static_cast<TimeUs>(t_us + 100), ""});
    if (i % 4 == 1) {
      rows.push_back({InputKind::telemetry, static_cast<TimeUs>(t_us),
                      pack_telemetry(test::make_telemetry(static_cast<TimeUs>(t_us), i * 0.005))});
    }
    if (i == 1234) rows.push_back({InputKind::operator_input, 7, R"({"op":"reset_pose"})"});
  }
  std::size_t bytes = 0;
  expect_identical(round_trip(rows, 40, &bytes), rows);
  // The compact coding is the point: well under a quarter of the raw datagram bytes.
  EXPECT_LT(static_cast<double>(bytes), 0.25 * static_cast<double>(raw_total))
      << bytes << " of " << raw_total;
}

TEST(InputCodec, ArbitraryBytesAndNumberEdgeCasesRoundTrip) {
  std::mt19937 rng(11);
  std::vector<InputRow> rows;
  const char* tricky[] = {"-0",
                          "-0.000",
                          "007.50",
                          "1.",
                          ".5",
                          "-",
                          "--1",
                          "1e-5",
                          "12345678901234567890123",
                          "9999999999999999999",
                          "999999999999999999",
                          "1.2.3",
                          "-12-34",
                          "0.000000000000000001",
                          "{\"v\":1,\"seq\":-0,\"x\":[1,-1,0.10]}",
                          ""};
  for (const char* s : tricky) rows.push_back({InputKind::glove_datagram, 1, s});
  for (int i = 0; i < 3000; ++i) {
    std::string p(rng() % 64, '\0');
    for (char& c : p) c = "0123456789-.,{}\"ab\x00\xff"[rng() % 19];
    rows.push_back({static_cast<InputKind>(rng() % 4), static_cast<TimeUs>(rng()) - (1ll << 31), p});
  }
  expect_identical(round_trip(rows, 1), rows);
  expect_identical(round_trip(rows, 97), rows);
}

TEST(InputCodec, MoreShapesThanTheTemplateCapFallBackToRawLosslessly) {
  std::vector<InputRow> rows;
  for (std::size_t i = 0; i < kMaxTemplates + 50; ++i) {
    std::string letters;  // a distinct text shape per row: i in base 26
    for (std::size_t v = i; v > 0 || letters.empty(); v /= 26)
      letters.push_back(static_cast<char>('a' + v % 26));
    rows.push_back({InputKind::glove_datagram, static_cast<TimeUs>(i),
                    "{\"" + letters + "\":" + std::to_string(i) + "}"});
  }
  expect_identical(round_trip(rows, 500), rows);
}

TEST(TelemetryPack, RoundTripIsExactAndGarbageIsRefused) {
  Telemetry t = test::make_telemetry(123456789, 3.25);
  t.battery_pct = std::nan("");
  t.gripper_closed = true;
  const auto u = unpack_telemetry(pack_telemetry(t));
  ASSERT_TRUE(u);
  EXPECT_EQ(pack_telemetry(*u), pack_telemetry(t));
  EXPECT_EQ(u->now_us, t.now_us);
  EXPECT_EQ(u->mode, "SIM");
  EXPECT_TRUE(u->gripper_closed);
  EXPECT_EQ(u->pos_ned_m.x, t.pos_ned_m.x);
  EXPECT_TRUE(std::isnan(u->battery_pct));
  EXPECT_FALSE(unpack_telemetry("garbage"));
  std::string bad = pack_telemetry(t);
  bad.pop_back();
  EXPECT_FALSE(unpack_telemetry(bad));
}

}  // namespace
}  // namespace g2u::storage
