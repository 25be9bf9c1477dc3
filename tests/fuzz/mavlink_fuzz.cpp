// Fuzz target: the MAVLink v2 stream parser (Parser::feed, feed_datagram) and the typed decoders
// (decode()). The first input byte picks the chunk sizes the stream is fed in; the rest is the
// byte stream.
//
// Checks: ParserCounters' invariant bytes_in == frame_bytes + garbage_bytes + pending_bytes()
// after every call, and nothing pending after a datagram; feeding the same bytes in chunks or at
// once yields the same frames and the same counters; every frame yielded is one of ours (decode()
// gives a message), its payload is zero beyond its length, and decoding it then encoding the
// message gives the payload back byte for byte; a datagram yields the stream's frames first; an unsigned
// frame framed again by the Encoder parses back to the same frame.
#include <algorithm>
#include <cstring>
#include <span>
#include <vector>

#include "fuzz/fuzz_check.hpp"
#include "uav/mavlink/codec.hpp"

namespace {

using g2u::fuzz::check;
namespace mav = g2u::mavlink;

void check_counters(const mav::Parser& p, const char* where) {
  const mav::ParserCounters& c = p.counters();
  check(c.bytes_in == c.frame_bytes + c.garbage_bytes + p.pending_bytes(),
        "%s: bytes_in %llu != frame %llu + garbage %llu + pending %zu", where,
        static_cast<unsigned long long>(c.bytes_in), static_cast<unsigned long long>(c.frame_bytes),
        static_cast<unsigned long long>(c.garbage_bytes), p.pending_bytes());
}

bool same_frame(const mav::Frame& a, const mav::Frame& b) {
  return a.len == b.len && a.incompat_flags == b.incompat_flags && a.compat_flags == b.compat_flags &&
         a.seq == b.seq && a.sysid == b.sysid && a.compid == b.compid && a.msgid == b.msgid &&
         a.payload == b.payload && a.checksum == b.checksum && a.signature == b.signature;
}

bool same_counters(const mav::ParserCounters& a, const mav::ParserCounters& b) {
  return a.bytes_in == b.bytes_in && a.frames_ok == b.frames_ok && a.frame_bytes == b.frame_bytes &&
         a.bad_crc == b.bad_crc && a.unknown_msgid == b.unknown_msgid && a.bad_incompat == b.bad_incompat &&
         a.v1_skipped == b.v1_skipped && a.truncated == b.truncated && a.garbage_bytes == b.garbage_bytes;
}

void check_frame(const mav::Frame& f) {
  for (std::size_t i = f.len; i < f.payload.size(); ++i)
    check(f.payload[i] == 0, "payload byte %zu past len", i);
  check((f.incompat_flags & ~mav::kIncompatSigned) == 0, "incompat flags 0x%02x", f.incompat_flags);
  const mav::MessageInfo* info = mav::find_message_info(f.msgid);
  check(info != nullptr, "msgid %u yielded but unknown", f.msgid);
  const std::optional<mav::Message> m = mav::decode(f);
  check(m.has_value(), "msgid %u yielded but decode() failed", f.msgid);
  // decode -> encode gives the (zero-filled) payload back.
  std::visit(
      [&f](const auto& msg) {
        using M = std::decay_t<decltype(msg)>;
        std::array<std::uint8_t, M::kMaxLen> out{};
        msg.encode(out);
        check(std::memcmp(out.data(), f.payload.data(), M::kMaxLen) == 0,
              "msgid %u: decode+encode changed the payload", f.msgid);
      },
      *m);
  if (f.is_signed()) return;
  // Framed again from its own header fields, it parses back to the same frame.
  mav::Encoder enc(f.sysid, f.compid);
  enc.set_next_seq(f.seq);
  std::array<std::uint8_t, mav::kMaxFrameLen> wire{};
  const std::size_t n =
      enc.encode_payload_into(f.msgid, info->crc_extra, std::span(f.payload.data(), f.len), wire);
  mav::Parser p;
  const std::vector<mav::Frame> back = p.feed_datagram(std::span(wire.data(), n));
  check(back.size() == 1, "re-encoded frame of msgid %u parsed into %zu frames", f.msgid, back.size());
  const mav::Frame& b = back[0];
  check(b.msgid == f.msgid && b.sysid == f.sysid && b.compid == f.compid && b.seq == f.seq &&
            b.payload == f.payload && b.compat_flags == 0 && b.incompat_flags == 0,
        "re-encoded frame of msgid %u differs", f.msgid);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t chunk = 1 + data[0] % 64;  // 1..64 bytes per push
  const std::span<const std::uint8_t> bytes(data + 1, size - 1);

  // The stream at once.
  mav::Parser whole;
  const std::vector<mav::Frame> at_once = whole.feed(bytes);
  check_counters(whole, "feed");

  // The same stream in chunks.
  mav::Parser chunked;
  std::vector<mav::Frame> in_chunks;
  for (std::size_t at = 0; at < bytes.size(); at += chunk) {
    const std::size_t n = std::min(chunk, bytes.size() - at);
    for (mav::Frame& f : chunked.feed(bytes.subspan(at, n))) in_chunks.push_back(f);
    check_counters(chunked, "feed (chunk)");
  }
  check(in_chunks.size() == at_once.size(), "%zu frames in chunks of %zu, %zu at once", in_chunks.size(),
        chunk, at_once.size());
  for (std::size_t i = 0; i < at_once.size(); ++i)
    check(same_frame(in_chunks[i], at_once[i]), "frame %zu differs", i);
  check(same_counters(whole.counters(), chunked.counters()), "counters depend on the chunking");
  check(whole.pending_bytes() == chunked.pending_bytes(), "pending bytes depend on the chunking");
  for (const mav::Frame& f : at_once) check_frame(f);

  // The stream as one datagram: nothing stays pending.
  mav::Parser datagram;
  const std::vector<mav::Frame> frames = datagram.feed_datagram(bytes);
  check_counters(datagram, "feed_datagram");
  check(datagram.pending_bytes() == 0, "%zu bytes pending after a datagram", datagram.pending_bytes());
  // Up to where the stream waits for more bytes, a datagram is parsed the same way.
  check(frames.size() >= at_once.size(), "a datagram yielded fewer frames than the stream");
  for (std::size_t i = 0; i < at_once.size(); ++i)
    check(same_frame(frames[i], at_once[i]), "datagram frame %zu differs from the stream's", i);
  for (const mav::Frame& f : frames) check_frame(f);
  return 0;
}
