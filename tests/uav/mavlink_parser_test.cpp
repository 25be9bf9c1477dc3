// MAVLink streaming parser: chunking, resynchronisation, corruption, signed/v1/len-0 frames, fuzz.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "uav/mavlink/codec.hpp"

namespace g2u::mavlink {
namespace {

using Bytes = std::vector<std::uint8_t>;

// Independent bitwise CRC-16/MCRF4XX (reflected 0x1021 = 0x8408), to check the parser's verdicts.
std::uint16_t crc_bitwise(const std::uint8_t* p, std::size_t n, std::uint16_t crc = 0xFFFF) {
  for (std::size_t i = 0; i < n; ++i) {
    crc ^= p[i];
    for (int b = 0; b < 8; ++b) crc = (crc & 1) ? static_cast<std::uint16_t>((crc >> 1) ^ 0x8408) : crc >> 1;
  }
  return crc;
}

// Checks a yielded frame against the independent CRC.
bool crc_ok(const Frame& f) {
  const MessageInfo* info = find_message_info(f.msgid);
  if (info == nullptr) return false;
  Bytes h = {static_cast<std::uint8_t>(f.len),
             f.incompat_flags,
             f.compat_flags,
             f.seq,
             f.sysid,
             f.compid,
             static_cast<std::uint8_t>(f.msgid),
             static_cast<std::uint8_t>(f.msgid >> 8),
             static_cast<std::uint8_t>(f.msgid >> 16)};
  h.insert(h.end(), f.payload.begin(), f.payload.begin() + f.len);
  h.push_back(info->crc_extra);
  return crc_bitwise(h.data(), h.size()) == f.checksum;
}

void append(Bytes& dst, const Bytes& src) { dst.insert(dst.end(), src.begin(), src.end()); }

// A stream of mixed telemetry frames; returns the frames' boundaries too.
Bytes telemetry_stream(int n, std::vector<std::size_t>* sizes = nullptr) {
  Encoder e(1, 1);
  Bytes s;
  for (int i = 0; i < n; ++i) {
    Bytes f;
    switch (i % 5) {
      case 0:
        f = e.encode(Heartbeat{0x00060000, 2, 12, 129, 4, 3});
        break;
      case 1:
        f = e.encode(
            Attitude{static_cast<std::uint32_t>(i), 0.1f * static_cast<float>(i), -0.2f, 3.0f, 0, 0, 0});
        break;
      case 2:
        f = e.encode(
            LocalPositionNed{static_cast<std::uint32_t>(i), 1, 2, -3.0f * static_cast<float>(i), 0.5f, 0, 0});
        break;
      case 3:
        f = e.encode(ExtendedSysState{0, kLandedInAir});
        break;
      default: {
        CommandAck a;
        a.command = kCmdComponentArmDisarm;
        a.result = static_cast<std::uint8_t>(i % 6);
        f = e.encode(a);
      }
    }
    if (sizes) sizes->push_back(f.size());
    append(s, f);
  }
  return s;
}

void expect_invariant(const Parser& p) {
  const auto& c = p.counters();
  EXPECT_EQ(c.bytes_in, c.frame_bytes + c.garbage_bytes + p.pending_bytes());
}

Bytes rebuild_crc(Bytes f, std::uint8_t crc_extra) {
  const std::size_t len = f[1];
  const std::uint16_t crc = crc_bitwise(&f[1], 9 + len, 0xFFFF);
  const std::uint16_t c2 = crc_bitwise(&crc_extra, 1, crc);
  f[10 + len] = static_cast<std::uint8_t>(c2);
  f[11 + len] = static_cast<std::uint8_t>(c2 >> 8);
  return f;
}

TEST(MavlinkParser, SplitAtEveryByteBoundary) {
  const Bytes s = telemetry_stream(6);
  for (std::size_t k = 0; k <= s.size(); ++k) {
    Parser p;
    auto a = p.feed(std::span(s.data(), k));
    const auto b = p.feed(std::span(s.data() + k, s.size() - k));
    a.insert(a.end(), b.begin(), b.end());
    ASSERT_EQ(a.size(), 6u) << "split at " << k;
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].seq, i);
    EXPECT_EQ(p.counters().garbage_bytes, 0u);
    EXPECT_EQ(p.pending_bytes(), 0u);
  }
}

TEST(MavlinkParser, OneByteAtATime) {
  const Bytes s = telemetry_stream(50);
  Parser p;
  std::size_t n = 0;
  for (const auto b : s) n += p.feed(std::span(&b, 1)).size();
  EXPECT_EQ(n, 50u);
  EXPECT_EQ(p.counters().frames_ok, 50u);
  expect_invariant(p);
}

TEST(MavlinkParser, GarbageBetweenFramesIsSkippedAndCounted) {
  std::vector<std::size_t> sizes;
  const Bytes good = telemetry_stream(20, &sizes);
  std::mt19937 rng(7);
  Bytes s;
  std::size_t off = 0, garbage = 0;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    const std::size_t g = rng() % 40;
    for (std::size_t j = 0; j < g; ++j) s.push_back(j % 7 == 0 ? kMagicV2 : static_cast<std::uint8_t>(rng()));
    garbage += g;
    s.insert(s.end(), good.begin() + off, good.begin() + off + sizes[i]);
    off += sizes[i];
  }
  Parser p;
  const auto frames = p.feed_datagram(s);
  ASSERT_EQ(frames.size(), 20u);
  for (std::size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(frames[i].seq, i);
  EXPECT_EQ(p.counters().garbage_bytes, garbage);
  expect_invariant(p);
}

TEST(MavlinkParser, CorruptedCrcIsDroppedAndNextFrameFound) {
  std::vector<std::size_t> sizes;
  Bytes s = telemetry_stream(3, &sizes);
  // Flip one bit in each position of the middle frame in turn: never accepted, the others always.
  for (std::size_t k = sizes[0]; k < sizes[0] + sizes[1]; ++k) {
    Bytes c = s;
    if (k == sizes[0]) continue;  // flipping the magic just makes garbage; covered elsewhere
    c[k] ^= 0x10;
    Parser p;
    const auto frames = p.feed(c);
    std::vector<int> seqs;
    for (const auto& f : frames) {
      EXPECT_TRUE(crc_ok(f));
      seqs.push_back(f.seq);
    }
    // A flip in len may make the frame look longer (waiting for bytes) but frame 2 is still found
    // once the stream ends with datagram semantics.
    if (seqs.size() != 2u) {
      Parser q;
      const auto frames2 = q.feed_datagram(c);
      seqs.clear();
      for (const auto& f : frames2) seqs.push_back(f.seq);
    }
    ASSERT_EQ(seqs, (std::vector<int>{0, 2})) << "flip at byte " << k;
  }
}

TEST(MavlinkParser, BadCrcCountedAndResumesAfterTheMagic) {
  Encoder e(1, 1);
  Bytes bad = e.encode(Attitude{1, 1, 2, 3, 4, 5, 6});
  bad[bad.size() - 1] ^= 0xFF;
  // A good frame hidden inside the bad frame's payload must still be found: bad CRC resumes at
  // the byte after the failed 0xFD, not after the whole claimed length.
  Encoder e2(2, 2);
  const Bytes inner = e2.encode(ExtendedSysState{1, 2});
  Bytes s(bad.begin(), bad.begin() + 12);
  append(s, inner);
  s.insert(s.end(), bad.begin() + 12, bad.end());
  s.resize(bad.size() + inner.size());
  Parser p;
  auto frames = p.feed_datagram(s);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].sysid, 2);
  EXPECT_EQ(p.counters().bad_crc, 1u);

  Parser q;
  frames = q.feed(bad);
  EXPECT_TRUE(frames.empty());
  EXPECT_EQ(q.counters().bad_crc, 1u);
  frames = q.feed(e.encode(Heartbeat{}));
  EXPECT_EQ(frames.size(), 1u);
  expect_invariant(q);
}

TEST(MavlinkParser, TruncatedFrameThenGoodFrame) {
  Encoder e(1, 1);
  const Bytes a = e.encode(Attitude{1, 1, 2, 3, 4, 5, 6});
  const Bytes b = e.encode(Heartbeat{5, 2, 3, 0, 4, 3});
  for (std::size_t cut = 1; cut < a.size(); ++cut) {
    Bytes s(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(cut));
    append(s, b);
    Parser p;  // stream semantics: b arrives, followed by more traffic
    auto frames = p.feed(s);
    auto more = p.feed(telemetry_stream(2));
    frames.insert(frames.end(), more.begin(), more.end());
    ASSERT_GE(frames.size(), 1u) << cut;
    bool found = false;
    for (const auto& f : frames) found |= (f.msgid == Heartbeat::kId && f.seq == 1);
    EXPECT_TRUE(found) << "cut at " << cut;
    Parser q;  // datagram semantics: nothing stays pending
    const auto d = q.feed_datagram(s);
    ASSERT_EQ(d.size(), 1u) << cut;
    EXPECT_EQ(d[0].seq, 1);
    EXPECT_EQ(q.pending_bytes(), 0u);
    expect_invariant(q);
  }
}

TEST(MavlinkParser, SignedFrameAcceptedWithSignatureExposed) {
  Encoder e(1, 1);
  Bytes f = e.encode(Heartbeat{0, 2, 12, 0, 3, 3});
  f[2] = kIncompatSigned;
  f = rebuild_crc(f, Heartbeat::kCrcExtra);
  for (std::uint8_t i = 0; i < kSignatureLen; ++i) f.push_back(static_cast<std::uint8_t>(0xA0 + i));
  append(f, e.encode(ExtendedSysState{0, 1}));
  Parser p;
  const auto frames = p.feed(f);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_TRUE(frames[0].is_signed());
  EXPECT_EQ(frames[0].signature[0], 0xA0);
  EXPECT_EQ(frames[0].signature[12], 0xAC);
  EXPECT_EQ(frames[0].wire_size(), 10u + 9u + 2u + 13u);
  EXPECT_FALSE(frames[1].is_signed());
  EXPECT_EQ(p.counters().garbage_bytes, 0u);
}

TEST(MavlinkParser, UnknownIncompatBitsDropped) {
  Encoder e(1, 1);
  Bytes f = e.encode(Heartbeat{0, 2, 12, 0, 3, 3});
  f[2] = 0x02;
  f = rebuild_crc(f, Heartbeat::kCrcExtra);
  append(f, e.encode(ExtendedSysState{0, 1}));
  Parser p;
  const auto frames = p.feed(f);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].msgid, ExtendedSysState::kId);
  EXPECT_EQ(p.counters().bad_incompat, 1u);
}

TEST(MavlinkParser, UnknownMsgidDroppedAndCounted) {
  Encoder e(1, 1);
  const std::uint8_t payload[4] = {1, 2, 3, 4};
  std::array<std::uint8_t, kMaxFrameLen> buf{};
  const std::size_t n = e.encode_payload_into(0x0400, 0, payload, buf);  // msgid 1024: not ours
  Bytes s(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
  append(s, e.encode(Heartbeat{}));
  Parser p;
  const auto frames = p.feed(s);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].msgid, 0u);
  EXPECT_EQ(p.counters().unknown_msgid, 1u);
}

TEST(MavlinkParser, ZeroLengthPayloadAccepted) {
  // node-mavlink sends len 0 for an all-zero payload.
  Bytes f = {kMagicV2, 0, 0, 0, 9, 1, 1, 245, 0, 0, 0, 0};
  f = rebuild_crc(f, ExtendedSysState::kCrcExtra);
  Parser p;
  const auto frames = p.feed(f);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].len, 0);
  const auto m = decode_as<ExtendedSysState>(frames[0]);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->landed_state, 0);
}

TEST(MavlinkParser, LongerPayloadThanKnownAccepted) {
  // A newer autopilot may send extension fields we do not know: CRC_EXTRA does not cover them.
  Encoder e(1, 1);
  std::array<std::uint8_t, 12> payload{};
  payload[0] = 3;
  payload[1] = 2;
  payload[11] = 0x55;
  std::array<std::uint8_t, kMaxFrameLen> buf{};
  const std::size_t n =
      e.encode_payload_into(ExtendedSysState::kId, ExtendedSysState::kCrcExtra, payload, buf);
  Parser p;
  const auto frames = p.feed(std::span(buf.data(), n));
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].len, 12);
  EXPECT_EQ(decode_as<ExtendedSysState>(frames[0])->landed_state, 2);
}

TEST(MavlinkParser, V1FramesSkippedAndCounted) {
  // v1 HEARTBEAT: FE len seq sys comp msgid payload crc (CRC also over CRC_EXTRA).
  Bytes v1 = {kMagicV1, 9, 0, 1, 1, 0, 0, 0, 0, 0, 2, 12, 0, 4, 3};
  const std::uint16_t c = crc_bitwise(&v1[1], v1.size() - 1);
  const std::uint8_t extra = Heartbeat::kCrcExtra;
  const std::uint16_t c2 = crc_bitwise(&extra, 1, c);
  v1.push_back(static_cast<std::uint8_t>(c2));
  v1.push_back(static_cast<std::uint8_t>(c2 >> 8));
  Bytes s = v1;
  Encoder e(1, 1);
  append(s, e.encode(Heartbeat{}));
  Parser p;
  const auto frames = p.feed(s);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(p.counters().v1_skipped, 1u);
  EXPECT_EQ(p.counters().garbage_bytes, 0u);
  expect_invariant(p);
}

TEST(MavlinkParser, SequenceGapsCountedPerSender) {
  Encoder a(1, 1), b(2, 1);
  Bytes s;
  for (const int seq : {254, 255, 0, 3, 4}) {  // wraps, then loses 1 and 2
    a.set_next_seq(static_cast<std::uint8_t>(seq));
    append(s, a.encode(Heartbeat{}));
    append(s, b.encode(Heartbeat{}));
  }
  Parser p;
  EXPECT_EQ(p.feed(s).size(), 10u);
  EXPECT_EQ(p.link_stats(1, 1).received, 5u);
  EXPECT_EQ(p.link_stats(1, 1).lost, 2u);
  EXPECT_EQ(p.link_stats(2, 1).lost, 0u);
  EXPECT_EQ(p.link_stats(9, 9).received, 0u);
  EXPECT_EQ(p.links().size(), 2u);
}

TEST(MavlinkParser, RandomBytesNeverYieldBadFrames) {
  std::mt19937 rng(12345);
  Parser p;
  Bytes chunk;
  std::size_t total = 0;
  while (total < 200000) {
    chunk.resize(1 + rng() % 300);
    for (auto& b : chunk) {
      const auto r = rng();
      // Bias toward the magic bytes and small lengths so many candidates reach the CRC check.
      b = (r % 16 == 0) ? kMagicV2 : (r % 16 == 1) ? kMagicV1 : static_cast<std::uint8_t>(r >> 8);
    }
    total += chunk.size();
    for (const auto& f : p.feed(chunk)) EXPECT_TRUE(crc_ok(f));
  }
  expect_invariant(p);
  EXPECT_GT(p.counters().unknown_msgid, 0u);
}

TEST(MavlinkParser, RandomBytesWithEmbeddedFramesFindsThemAll) {
  std::mt19937 rng(99);
  Encoder e(1, 1);
  Parser p;
  std::size_t yielded_ours = 0;
  const int kFrames = 2000;
  for (int i = 0; i < kFrames; ++i) {
    Bytes s(rng() % 64);
    for (auto& b : s) b = (rng() % 8 == 0) ? kMagicV2 : static_cast<std::uint8_t>(rng());
    append(s, e.encode(LocalPositionNed{static_cast<std::uint32_t>(i), 1, 2, 3, 4, 5, 6}));
    // Random chunking.
    std::size_t off = 0;
    while (off < s.size()) {
      const std::size_t n = std::min<std::size_t>(1 + rng() % 50, s.size() - off);
      for (const auto& f : p.feed(std::span(s.data() + off, n))) {
        ASSERT_TRUE(crc_ok(f));
        if (f.msgid == LocalPositionNed::kId && f.sysid == 1) {
          EXPECT_EQ(decode_as<LocalPositionNed>(f)->time_boot_ms, yielded_ours);
          ++yielded_ours;
        }
      }
      off += n;
    }
  }
  // The last frame may wait behind a bogus candidate claiming a long payload: flush with a
  // datagram.
  for (const auto& f : p.feed_datagram({})) {
    if (f.msgid == LocalPositionNed::kId) ++yielded_ours;
  }
  EXPECT_EQ(yielded_ours, static_cast<std::size_t>(kFrames));
  expect_invariant(p);
}

}  // namespace
}  // namespace g2u::mavlink
