// Fuzz target: the recorder's input codec (storage/input_codec.hpp) and telemetry packing
// (storage/telemetry_pack.hpp). The first input byte picks the mode:
//   even: round trip. The rest is a list of inputs, each [kind & flags byte][2-byte time step]
//         [1-byte length][payload]; they are encoded (a chunk ends where the flags say), then the
//         chunks decoded in order must give every input back, kind, time and payload bit for bit;
//         telemetry payloads that unpack are packed again and must give themselves back.
//   odd:  damaged chunk. The rest is the inflated bytes of a chunk, decoded after a valid chunk of
//         glove datagrams (so template references can hit): it decodes or throws
//         std::runtime_error, never reads outside, and what it decodes encodes again losslessly.
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzz/fuzz_check.hpp"
#include "storage/input_codec.hpp"
#include "storage/telemetry_pack.hpp"

namespace {

using g2u::fuzz::check;
namespace st = g2u::storage;

bool same_rows(const std::vector<st::InputRow>& a, const std::vector<st::InputRow>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].kind != b[i].kind || a[i].now_us != b[i].now_us || a[i].payload != b[i].payload) return false;
  }
  return true;
}

// Encodes rows, a chunk ending after each row whose index is in `ends` (and after the last), and
// decodes the chunks in order.
std::vector<st::InputRow> round_trip(const std::vector<st::InputRow>& rows, const std::vector<bool>& ends) {
  st::InputEncoder enc;
  st::InputDecoder dec;
  std::vector<st::InputRow> out;
  auto flush = [&] {
    std::size_t raw_size = 0;
    const std::string chunk = enc.finish_chunk(raw_size);
    if (!chunk.empty()) dec.decode_chunk(chunk, raw_size, out);
  };
  for (std::size_t i = 0; i < rows.size(); ++i) {
    enc.add(rows[i].kind, rows[i].now_us, rows[i].payload);
    if (ends[i]) flush();
  }
  flush();
  return out;
}

void check_telemetry(std::string_view bytes) {
  const std::optional<g2u::Telemetry> t = st::unpack_telemetry(bytes);
  if (!t) return;
  const std::string packed = st::pack_telemetry(*t);
  check(packed.size() == bytes.size(), "telemetry packed to %zu bytes from %zu", packed.size(), bytes.size());
  // Byte 9 holds three flag bits; bytes 99..114 are the two spare doubles (written as zero).
  for (std::size_t i = 0; i < packed.size(); ++i) {
    auto b = static_cast<unsigned char>(bytes[i]);
    if (i == 9) b &= 7u;
    if (i >= 99 && i < 115) b = 0;
    check(static_cast<unsigned char>(packed[i]) == b, "telemetry byte %zu changed", i);
  }
  const std::optional<g2u::Telemetry> back = st::unpack_telemetry(packed);
  check(back && st::pack_telemetry(*back) == packed, "packed telemetry does not unpack to itself");
}

// Glove datagrams of one shape, as a session starts: their chunk primes the decoder's templates.
std::string priming_chunk(st::InputEncoder& enc, std::size_t& raw_size) {
  const char* frames[] = {
      R"({"v":1,"glove":"G2U-01","seq":1,"t_us":10000,"imu":{"wrist":{"acc":[0.0100,-0.0200,1.0000],"gyr":[0.300,-0.100,0.000]}},"bat_v":3.92,"btn":0})",
      R"({"v":1,"glove":"G2U-01","seq":2,"t_us":15000,"imu":{"wrist":{"acc":[0.0110,-0.0190,0.9990],"gyr":[0.310,-0.120,0.020]}},"bat_v":3.92,"btn":0})",
  };
  std::int64_t t = 10'000;
  for (const char* f : frames) enc.add(st::InputKind::glove_datagram, t += 5000, f);
  enc.add(st::InputKind::tick, t += 1000, "");
  return enc.finish_chunk(raw_size);
}

void damaged(std::string_view raw) {
  st::InputEncoder enc;
  st::InputDecoder dec;
  std::size_t primed_size = 0;
  const std::string primed = priming_chunk(enc, primed_size);
  std::vector<st::InputRow> rows;
  dec.decode_chunk(primed, primed_size, rows);
  const std::size_t first = rows.size();
  try {
    dec.decode_chunk(st::deflate_bytes(raw, 1), raw.size(), rows);
  } catch (const std::runtime_error&) {
    return;  // a malformed chunk: refused, as documented
  }
  // What came out is a valid input sequence: it survives another round trip.
  const std::vector<st::InputRow> damaged_rows(rows.begin() + static_cast<std::ptrdiff_t>(first), rows.end());
  const std::vector<bool> ends(damaged_rows.size(), false);
  check(same_rows(round_trip(damaged_rows, ends), damaged_rows), "decoded rows do not survive re-encoding");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  g2u::fuzz::Cursor in(data, size);
  if (in.byte() & 1u) {
    damaged(in.rest());
    return 0;
  }
  std::vector<st::InputRow> rows;
  std::vector<bool> ends;
  std::int64_t now_us = 1'000'000;
  while (!in.empty()) {
    const std::uint8_t head = in.byte();
    st::InputRow r;
    r.kind = static_cast<st::InputKind>(head & 3u);
    // Time moves mostly forward; bit 3 steps it back (a replayed clock must round-trip too).
    const std::int64_t step = in.u16();
    now_us += (head & 8u) ? -step : step;
    r.now_us = now_us;
    r.payload = std::string(in.take(in.byte()));
    if (r.kind == st::InputKind::telemetry) check_telemetry(r.payload);
    rows.push_back(std::move(r));
    ends.push_back((head & 4u) != 0);
  }
  check(same_rows(round_trip(rows, ends), rows), "inputs do not survive the codec");
  return 0;
}
