// MAVLink 2 signing: the fixed test vector, signing, verification, every rejection reason and the
// timestamp rules (per stream, the new-stream window, the sender's strictly increasing timestamp).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "uav/mavlink/codec.hpp"
#include "uav/mavlink/signing.hpp"

namespace g2u::mavlink {
namespace {

using Bytes = std::vector<std::uint8_t>;

std::string hex(const Bytes& b) {
  static const char* d = "0123456789abcdef";
  std::string s;
  for (const auto x : b) {
    s += d[x >> 4];
    s += d[x & 15];
  }
  return s;
}

SigningKey counting_key() {  // 00 01 02 .. 1f
  SigningKey k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(i);
  return k;
}

SigningKey other_key() {
  SigningKey k = counting_key();
  k[31] ^= 0x80;
  return k;
}

Heartbeat gcs_heartbeat() {
  Heartbeat hb;
  hb.type = kMavTypeGcs;
  hb.autopilot = kAutopilotInvalid;
  hb.system_status = kStateActive;
  return hb;
}

// 2026-01-01 00:00:00 UTC as a signing timestamp.
constexpr std::uint64_t kTs2026 = 34'715'520'000'000;

// The one frame in bytes (CRC checked by the parser), or a failure.
Frame parse_one(const Bytes& wire) {
  Parser p;
  const auto frames = p.feed_datagram(wire);
  EXPECT_EQ(frames.size(), 1u) << hex(wire);
  return frames.empty() ? Frame{} : frames[0];
}

// A frame signed by a sender with key at now_ts (sysid 1, compid 1 unless given).
Bytes signed_frame(Signing& sender, std::uint64_t now_ts, std::uint8_t sysid = 1) {
  Encoder e(sysid, 1);
  Bytes f = e.encode(Attitude{1000, 0.1f, -0.2f, 0.3f, 0, 0, 0});
  EXPECT_TRUE(sender.sign(f, now_ts));
  return f;
}

// Recomputes a frame's checksum after a test altered it (so the parser lets it through).
void fix_crc(Bytes& f) {
  const std::size_t len = f[1];
  const MessageInfo* info = find_message_info(f[7] | (f[8] << 8) | (f[9] << 16));
  ASSERT_NE(info, nullptr);
  const std::uint16_t crc =
      frame_crc(std::span<const std::uint8_t>(f.data(), kHeaderLen + len), info->crc_extra);
  f[kHeaderLen + len] = static_cast<std::uint8_t>(crc);
  f[kHeaderLen + len + 1] = static_cast<std::uint8_t>(crc >> 8);
}

TEST(SigningTimestamp, TenMicrosecondsSince2015) {
  constexpr std::int64_t kEpochUs = kSigningEpochUnixS * 1'000'000;
  EXPECT_EQ(signing_timestamp(kEpochUs), 0u);
  EXPECT_EQ(signing_timestamp(kEpochUs - 5'000'000), 0u);  // a clock before 2015: 0
  EXPECT_EQ(signing_timestamp(kEpochUs + 1'000'000), 100'000u);
  EXPECT_EQ(signing_timestamp(kEpochUs + 19), 1u);                     // truncated to 10 us
  EXPECT_EQ(signing_timestamp(1'767'225'600LL * 1'000'000), kTs2026);  // 2026-01-01T00:00:00Z
  EXPECT_EQ(signing_timestamp(INT64_MAX), kSigningTimestampMax);
}

TEST(SigningKeyText, SixtyFourHexDigits) {
  std::string err;
  const auto k =
      parse_signing_key("000102030405060708090a0b0c0d0e0f101112131415161718191A1B1C1D1E1F\n", &err);
  ASSERT_TRUE(k) << err;
  EXPECT_EQ(*k, counting_key());
  EXPECT_TRUE(
      parse_signing_key("  \t000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f \r\n", &err));
}

TEST(SigningKeyText, MalformedKeysRefusedWithoutQuotingThem) {
  const std::string good = "000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f";
  for (const std::string& bad : {std::string(), good.substr(2), good + "00", "zz" + good.substr(2),
                                 good.substr(0, 30) + " " + good.substr(31), std::string(64, '0')}) {
    std::string err;
    EXPECT_FALSE(parse_signing_key(bad, &err)) << bad;
    EXPECT_FALSE(err.empty());
    if (bad.size() > 8) {
      EXPECT_EQ(err.find(bad.substr(2, 8)), std::string::npos) << err;
    }
  }
  std::string err;
  EXPECT_FALSE(parse_signing_key(std::string(64, '0'), &err));
  EXPECT_NE(err.find("all-zero"), std::string::npos) << err;
}

// The documented vector (docs/mavlink.md "Signing"), produced by node-mavlink 2.3.0 (Node's
// OpenSSL SHA-256): the GCS HEARTBEAT seq 0 from 255/190, key 00..1f, link id 1, 2026-01-01.
TEST(SigningVector, GcsHeartbeatMatchesNodeMavlink) {
  Encoder e(255, 190);
  Bytes f = e.encode(gcs_heartbeat());
  EXPECT_EQ(hex(f), "fd09000000ffbe0000000000000006080004033d48");
  Signing s(counting_key(), {UnsignedPolicy::reject, 1});
  ASSERT_TRUE(s.sign(f, kTs2026));
  EXPECT_EQ(hex(f), "fd09010000ffbe000000000000000608000403dab00100e03cd6921fb8e3f894a397");
  Signing rx(counting_key());
  EXPECT_EQ(rx.check(parse_one(f), kTs2026), SignatureVerdict::signed_ok);
}

TEST(SigningSign, SignedFrameShape) {
  Signing s(counting_key(), {UnsignedPolicy::reject, 7});
  Encoder e(255, 190);
  const Bytes unsigned_frame = e.encode(gcs_heartbeat());
  Bytes f = unsigned_frame;
  ASSERT_TRUE(s.sign(f, 123456));
  ASSERT_EQ(f.size(), unsigned_frame.size() + kSignatureLen);
  EXPECT_EQ(f[2], kIncompatSigned);
  const Frame pf = parse_one(f);  // the checksum was recomputed over the new flags
  EXPECT_TRUE(pf.is_signed());
  EXPECT_EQ(pf.signature[0], 7);  // link id
  std::uint64_t ts = 0;
  for (int i = 0; i < 6; ++i) ts |= static_cast<std::uint64_t>(pf.signature[1 + i]) << (8 * i);
  EXPECT_EQ(ts, 123456u);
  EXPECT_EQ(s.counters().signed_out, 1u);
  // The same payload, header and seq as before: only the flags, checksum and trailer differ.
  EXPECT_TRUE(std::equal(unsigned_frame.begin() + 3, unsigned_frame.end() - 2, f.begin() + 3));
}

TEST(SigningSign, RefusesWhatItCannotSign) {
  Signing s(counting_key());
  Encoder e(1, 1);
  Bytes f = e.encode(gcs_heartbeat());
  ASSERT_TRUE(s.sign(f, 1));
  Bytes twice = f;
  EXPECT_FALSE(s.sign(twice, 2));  // already signed
  EXPECT_EQ(twice, f);
  Bytes cut = e.encode(gcs_heartbeat());
  cut.pop_back();
  EXPECT_FALSE(s.sign(cut, 3));  // incomplete
  Bytes unknown = e.encode(gcs_heartbeat());
  unknown[7] = 0xEE;  // msgid 0xEE: no CRC_EXTRA in our table
  EXPECT_FALSE(s.sign(unknown, 4));
  Bytes empty;
  EXPECT_FALSE(s.sign(empty, 5));
  EXPECT_EQ(s.counters().signed_out, 1u);
}

TEST(SigningSign, TimestampStrictlyIncreasesAndNeverLagsTheClock) {
  Signing s(counting_key());
  Signing rx(counting_key());
  std::uint64_t last = 0;
  // A clock that stands still, jumps ahead, then goes back by a minute.
  const std::uint64_t clock[] = {kTs2026,
                                 kTs2026,
                                 kTs2026,
                                 kTs2026 + 500'000,
                                 kTs2026 + 500'000,
                                 kTs2026 - 6'000'000,
                                 kTs2026 - 6'000'000};
  for (const std::uint64_t now : clock) {
    const Bytes f = signed_frame(s, now);
    const Frame pf = parse_one(f);
    std::uint64_t ts = 0;
    for (int i = 0; i < 6; ++i) ts |= static_cast<std::uint64_t>(pf.signature[1 + i]) << (8 * i);
    EXPECT_GT(ts, last);
    EXPECT_GE(ts, now);
    last = ts;
    EXPECT_EQ(rx.check(pf, now), SignatureVerdict::signed_ok);  // each one newer on its stream
  }
  EXPECT_EQ(last, kTs2026 + 500'003);
}

TEST(SigningSign, LocalTimestampFollowsNewerValidFrames) {
  Signing vehicle(counting_key());
  Signing gcs(counting_key());
  // The vehicle's clock is 10 s ahead: once the GCS accepts its frame it signs after it.
  EXPECT_EQ(gcs.check(parse_one(signed_frame(vehicle, kTs2026 + 1'000'000)), kTs2026),
            SignatureVerdict::signed_ok);
  EXPECT_EQ(gcs.timestamp(), kTs2026 + 1'000'000);
  const Frame out = parse_one(signed_frame(gcs, kTs2026));
  std::uint64_t ts = 0;
  for (int i = 0; i < 6; ++i) ts |= static_cast<std::uint64_t>(out.signature[1 + i]) << (8 * i);
  EXPECT_EQ(ts, kTs2026 + 1'000'001);
}

TEST(SigningCheck, UnsignedRejectedOrAcceptedByPolicy) {
  Encoder e(1, 1);
  const Frame plain = parse_one(e.encode(gcs_heartbeat()));
  Signing strict(counting_key());
  EXPECT_EQ(strict.check(plain, kTs2026), SignatureVerdict::unsigned_rejected);
  EXPECT_FALSE(accepted(SignatureVerdict::unsigned_rejected));
  Signing lenient(counting_key(), {UnsignedPolicy::accept, 0});
  EXPECT_EQ(lenient.check(plain, kTs2026), SignatureVerdict::unsigned_accepted);
  EXPECT_TRUE(accepted(SignatureVerdict::unsigned_accepted));
  EXPECT_EQ(strict.counters().unsigned_rejected, 1u);
  EXPECT_EQ(lenient.counters().unsigned_accepted, 1u);
  // A lenient receiver still refuses a bad signature.
  Signing intruder(other_key());
  EXPECT_EQ(lenient.check(parse_one(signed_frame(intruder, kTs2026)), kTs2026),
            SignatureVerdict::bad_signature);
}

TEST(SigningCheck, WrongKeyIsABadSignatureAndChangesNothing) {
  Signing intruder(other_key());
  Signing rx(counting_key());
  const Frame f = parse_one(signed_frame(intruder, kTs2026 + 90'000'000));
  EXPECT_EQ(rx.check(f, kTs2026), SignatureVerdict::bad_signature);
  EXPECT_EQ(rx.counters().bad_signature, 1u);
  EXPECT_TRUE(rx.streams().empty());  // no stream was created
  EXPECT_EQ(rx.timestamp(), 0u);      // and its far-future timestamp moved nothing
}

TEST(SigningCheck, EveryAlteredByteFailsTheSignature) {
  Signing tx(counting_key());
  const Bytes good = signed_frame(tx, kTs2026);
  const std::size_t crc_at = kHeaderLen + good[1];
  int checked = 0;
  for (std::size_t i = 1; i < good.size() - kSignatureValueLen; ++i) {
    // Skipped: len and flags (the frame would not parse as one), msgid (no CRC_EXTRA), the CRC.
    if (i == 1 || i == 2 || (i >= 7 && i <= 9) || (i >= crc_at && i < crc_at + kChecksumLen)) continue;
    Bytes t = good;
    t[i] ^= 0x01;
    if (i < crc_at) fix_crc(t);  // the parser would drop it for its CRC otherwise
    Signing rx(counting_key());
    EXPECT_EQ(rx.check(parse_one(t), kTs2026), SignatureVerdict::bad_signature) << "byte " << i;
    ++checked;
  }
  for (std::size_t i = good.size() - kSignatureValueLen; i < good.size(); ++i) {  // the signature
    Bytes t = good;
    t[i] ^= 0x80;
    Signing rx(counting_key());
    EXPECT_EQ(rx.check(parse_one(t), kTs2026), SignatureVerdict::bad_signature) << "byte " << i;
    ++checked;
  }
  EXPECT_GT(checked, 30);
  Signing rx(counting_key());
  EXPECT_EQ(rx.check(parse_one(good), kTs2026), SignatureVerdict::signed_ok);
}

TEST(SigningCheck, ReplayAndOlderTimestampsOnAStream) {
  Signing tx(counting_key());
  Signing rx(counting_key());
  const Bytes first = signed_frame(tx, kTs2026);
  const Bytes second = signed_frame(tx, kTs2026 + 100);
  EXPECT_EQ(rx.check(parse_one(second), kTs2026), SignatureVerdict::signed_ok);
  EXPECT_EQ(rx.check(parse_one(second), kTs2026), SignatureVerdict::old_timestamp);  // replay: equal
  EXPECT_EQ(rx.check(parse_one(first), kTs2026), SignatureVerdict::old_timestamp);   // older
  EXPECT_EQ(rx.counters().old_timestamp, 2u);
  EXPECT_EQ(rx.check(parse_one(signed_frame(tx, kTs2026)), kTs2026), SignatureVerdict::signed_ok);
}

TEST(SigningCheck, StreamsAreSysidCompidLinkId) {
  Signing rx(counting_key());
  Signing link0(counting_key(), {UnsignedPolicy::reject, 0});
  Signing link1(counting_key(), {UnsignedPolicy::reject, 1});
  EXPECT_EQ(rx.check(parse_one(signed_frame(link0, kTs2026 + 50)), kTs2026), SignatureVerdict::signed_ok);
  // Older than link 0's last, but another link id, or another system: other streams.
  EXPECT_EQ(rx.check(parse_one(signed_frame(link1, kTs2026 + 10)), kTs2026), SignatureVerdict::signed_ok);
  Signing other_sys(counting_key());
  EXPECT_EQ(rx.check(parse_one(signed_frame(other_sys, kTs2026 + 20, 2)), kTs2026),
            SignatureVerdict::signed_ok);
  EXPECT_EQ(rx.streams().size(), 3u);
  // ...but within link 1's stream it is older.
  Signing link1_late(counting_key(), {UnsignedPolicy::reject, 1});
  EXPECT_EQ(rx.check(parse_one(signed_frame(link1_late, kTs2026 + 5)), kTs2026),
            SignatureVerdict::old_timestamp);
}

TEST(SigningCheck, NewStreamWithinAMinuteOfTheNewestTimestamp) {
  Signing rx(counting_key());
  // The newest timestamp is the receiver's clock here; a new stream may start up to 60 s behind.
  Signing a(counting_key());
  EXPECT_EQ(rx.check(parse_one(signed_frame(a, kTs2026 - kNewStreamWindow)), kTs2026),
            SignatureVerdict::signed_ok);
  Signing b(counting_key(), {UnsignedPolicy::reject, 1});
  EXPECT_EQ(rx.check(parse_one(signed_frame(b, kTs2026 - kNewStreamWindow - 1)), kTs2026),
            SignatureVerdict::old_timestamp);
  // The newest timestamp also comes from accepted frames: after one an hour ahead, a new stream at
  // the receiver's clock is too old.
  Signing ahead(counting_key(), {UnsignedPolicy::reject, 2});
  EXPECT_EQ(rx.check(parse_one(signed_frame(ahead, kTs2026 + 360'000'000)), kTs2026),
            SignatureVerdict::signed_ok);
  Signing c(counting_key(), {UnsignedPolicy::reject, 3});
  EXPECT_EQ(rx.check(parse_one(signed_frame(c, kTs2026)), kTs2026), SignatureVerdict::old_timestamp);
  EXPECT_EQ(rx.counters().signed_ok, 2u);
  EXPECT_EQ(rx.counters().old_timestamp, 2u);
  EXPECT_EQ(rx.counters().rejected(), 2u);
}

TEST(SigningCheck, LenZeroAndLongPayloadsVerify) {
  Signing tx(counting_key());
  Signing rx(counting_key());
  Encoder e(1, 1);
  // An all-zero payload (our encoder keeps 1 byte) and the longest message we send.
  Bytes zero = e.encode(ExtendedSysState{});
  ASSERT_TRUE(tx.sign(zero, kTs2026));
  EXPECT_EQ(rx.check(parse_one(zero), kTs2026), SignatureVerdict::signed_ok);
  Statustext st;
  st.severity = 6;
  for (std::size_t i = 0; i < st.text.size(); ++i) st.text[i] = static_cast<char>('a' + i % 26);
  st.id = 9;
  Bytes longer = e.encode(st);
  ASSERT_TRUE(tx.sign(longer, kTs2026));
  EXPECT_EQ(rx.check(parse_one(longer), kTs2026), SignatureVerdict::signed_ok);
}

TEST(SigningCheck, VerdictNames) {
  EXPECT_STREQ(to_string(SignatureVerdict::signed_ok), "signed_ok");
  EXPECT_STREQ(to_string(SignatureVerdict::unsigned_accepted), "unsigned_accepted");
  EXPECT_STREQ(to_string(SignatureVerdict::unsigned_rejected), "unsigned_rejected");
  EXPECT_STREQ(to_string(SignatureVerdict::bad_signature), "bad_signature");
  EXPECT_STREQ(to_string(SignatureVerdict::old_timestamp), "old_timestamp");
}

TEST(SenderEvidence, FollowsOnlyKeyHoldersAndTheBehindOneOnlyWhileTheLinkIsDown) {
  auto of = [](std::initializer_list<SignatureVerdict> vs) {
    SenderEvidence e;
    for (SignatureVerdict v : vs) e.add(v);
    return e;
  };
  for (bool up : {false, true}) {
    EXPECT_TRUE(may_follow_sender(of({SignatureVerdict::signed_ok}), up));
    EXPECT_TRUE(may_follow_sender(of({SignatureVerdict::unsigned_accepted}), up));
    EXPECT_TRUE(may_follow_sender(of({SignatureVerdict::bad_signature, SignatureVerdict::signed_ok}), up));
    EXPECT_FALSE(may_follow_sender(of({}), up));
    EXPECT_FALSE(may_follow_sender(of({SignatureVerdict::unsigned_rejected}), up));
    EXPECT_FALSE(may_follow_sender(of({SignatureVerdict::bad_signature}), up));
    EXPECT_FALSE(
        may_follow_sender(of({SignatureVerdict::bad_signature, SignatureVerdict::unsigned_rejected}), up));
  }
  EXPECT_TRUE(may_follow_sender(of({SignatureVerdict::old_timestamp}), false));
  EXPECT_FALSE(may_follow_sender(of({SignatureVerdict::old_timestamp}), true));
}

// Seen on ArduCopter SITL (master 90700977c553): a vehicle provisioned with a timestamp a day old and
// no GPS/RTC time signs a day behind the clock (its timestamp only grows by 1 per frame). The
// console refuses it as a new stream over a minute behind; once the vehicle gets one frame of ours
// (the mavlink C library's rule, which Signing follows: a newer valid timestamp moves its own
// forward) its next frames are current and are taken.
TEST(SigningCheck, AVehicleADayBehindCatchesUpOnceItHearsUs) {
  constexpr std::uint64_t kDay = 8'640'000'000;  // 10 us units
  Signing console(counting_key());
  Signing vehicle(counting_key());
  Bytes old_frame = signed_frame(vehicle, kTs2026 - kDay);
  SenderEvidence before;
  before.add(console.check(parse_one(old_frame), kTs2026));
  EXPECT_EQ(console.counters().old_timestamp, 1u);
  EXPECT_TRUE(may_follow_sender(before, /*link_up=*/false));  // so our frames reach it

  Encoder ours(255, 190);
  Bytes hb = ours.encode(gcs_heartbeat());
  ASSERT_TRUE(console.sign(hb, kTs2026 + 100));
  EXPECT_EQ(vehicle.check(parse_one(hb), kTs2026 - kDay + 10), SignatureVerdict::signed_ok);
  EXPECT_GE(vehicle.timestamp(), kTs2026 + 100);

  Bytes current = signed_frame(vehicle, kTs2026 - kDay + 20);  // its clock still a day behind
  EXPECT_EQ(console.check(parse_one(current), kTs2026 + 200), SignatureVerdict::signed_ok);
  EXPECT_EQ(console.counters().signed_ok, 1u);
}

TEST(WireBytes, RoundTripsSignedAndUnsignedFrames) {
  Encoder e(3, 4);
  Signing tx(counting_key());
  Bytes plain = e.encode(gcs_heartbeat());
  EXPECT_EQ(wire_bytes(parse_one(plain)), plain);
  Bytes sig = plain;
  ASSERT_TRUE(tx.sign(sig, 99));
  EXPECT_EQ(wire_bytes(parse_one(sig)), sig);
}

}  // namespace
}  // namespace g2u::mavlink
