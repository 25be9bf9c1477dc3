// Tests of the haptic command decoder and pattern player: strict types and bounds, pulse timing,
// ttl expiry and malformed commands never leaving a motor on.
#include <gtest/gtest.h>

#include <string>

#include "g2u_fw/haptic_command.hpp"
#include "g2u_fw/haptic_player.hpp"

namespace g2u::fw {
namespace {

const std::string kGood =
    R"({"v":1,"type":"haptic","seq":17,"level":2,"intensity":0.7,"pattern":"pulse","period_ms":250,"ttl_ms":600})";

HapticDecodeResult decode(const std::string& s, HapticCommand* c) {
  return decode_haptic(s.data(), s.size(), c);
}

TEST(HapticDecode, AcceptsTheDesignExample) {
  HapticCommand c;
  ASSERT_TRUE(decode(kGood, &c).ok());
  EXPECT_EQ(c.seq, 17u);
  EXPECT_EQ(c.level, 2);
  EXPECT_DOUBLE_EQ(c.intensity, 0.7);
  EXPECT_EQ(c.pattern, HapticPatternKind::pulse);
  EXPECT_EQ(c.period_ms, 250u);
  EXPECT_EQ(c.ttl_ms, 600u);
}

TEST(HapticDecode, ToleratesWhitespaceUnknownKeysAndOrder) {
  HapticCommand c;
  const std::string s =
      " {\n \"ttl_ms\" : 300, \"extra\": {\"a\":[1,2,{\"b\":null}],\"s\":\"x\\\"y\"}, \"type\":\"haptic\","
      "\"v\":1, \"seq\":4294967295, \"level\":9, \"pattern\":\"continuous\", \"intensity\":1e0, \"ok\":true "
      "} ";
  const HapticDecodeResult r = decode(s, &c);
  ASSERT_TRUE(r.ok()) << to_string(r.error) << " " << r.field;
  EXPECT_EQ(c.seq, 4294967295u);
  EXPECT_EQ(c.pattern, HapticPatternKind::continuous);
  EXPECT_DOUBLE_EQ(c.intensity, 1.0);
  HapticCommand off;
  ASSERT_TRUE(decode(R"({"v":1,"type":"haptic","seq":3,"level":0,"ttl_ms":100})", &off).ok());
  EXPECT_EQ(off.level, 0);
}

TEST(HapticDecode, RejectsWithReasonAndField) {
  struct Case {
    std::string text;
    HapticDecodeError error;
    std::string field;
  } cases[] = {
      {"", HapticDecodeError::syntax, ""},
      {"[1,2]", HapticDecodeError::not_object, ""},
      {"{\"v\":1", HapticDecodeError::syntax, ""},
      {kGood + "x", HapticDecodeError::syntax, ""},
      {R"({"v":2,"type":"haptic","seq":1,"level":1,"intensity":0.5,"pattern":"continuous","ttl_ms":100})",
       HapticDecodeError::bad_version, "v"},
      {R"({"v":1,"type":"led","seq":1,"level":1,"intensity":0.5,"pattern":"continuous","ttl_ms":100})",
       HapticDecodeError::bad_type, "type"},
      {R"({"v":1,"type":"haptic","seq":1,"level":"2","intensity":0.5,"pattern":"continuous","ttl_ms":100})",
       HapticDecodeError::wrong_type, "level"},
      {R"({"v":1,"type":"haptic","seq":1.5,"level":2,"intensity":0.5,"pattern":"continuous","ttl_ms":100})",
       HapticDecodeError::wrong_type, "seq"},
      {R"({"v":1,"type":"haptic","seq":-1,"level":2,"intensity":0.5,"pattern":"continuous","ttl_ms":100})",
       HapticDecodeError::out_of_range, "seq"},
      {R"({"v":1,"type":"haptic","seq":4294967296,"level":2,"intensity":0.5,"pattern":"continuous","ttl_ms":100})",
       HapticDecodeError::out_of_range, "seq"},
      {R"({"v":1,"type":"haptic","seq":1,"level":10,"intensity":0.5,"pattern":"continuous","ttl_ms":100})",
       HapticDecodeError::out_of_range, "level"},
      {R"({"v":1,"type":"haptic","seq":1,"level":2,"intensity":1.5,"pattern":"continuous","ttl_ms":100})",
       HapticDecodeError::out_of_range, "intensity"},
      {R"({"v":1,"type":"haptic","seq":1,"level":2,"intensity":0.5,"pattern":"continuous","ttl_ms":0})",
       HapticDecodeError::out_of_range, "ttl_ms"},
      {R"({"v":1,"type":"haptic","seq":1,"level":2,"intensity":0.5,"pattern":"continuous","ttl_ms":60000})",
       HapticDecodeError::out_of_range, "ttl_ms"},
      {R"({"v":1,"type":"haptic","seq":1,"level":2,"intensity":0.5,"pattern":"pulse","period_ms":5,"ttl_ms":100})",
       HapticDecodeError::out_of_range, "period_ms"},
      {R"({"v":1,"type":"haptic","seq":1,"level":2,"intensity":0.5,"pattern":"pulse","ttl_ms":100})",
       HapticDecodeError::missing_field, "period_ms"},
      {R"({"v":1,"type":"haptic","seq":1,"level":2,"pattern":"continuous","ttl_ms":100})",
       HapticDecodeError::missing_field, "intensity"},
      {R"({"v":1,"type":"haptic","seq":1,"level":2,"intensity":0.5,"pattern":"buzz","ttl_ms":100})",
       HapticDecodeError::bad_pattern, "pattern"},
      {R"({"v":1,"type":"haptic","seq":1,"level":2,"intensity":0.5,"pattern":"continuous"})",
       HapticDecodeError::missing_field, "ttl_ms"},
      {R"({"v":1,"type":"haptic","seq":1,"level":2,"level":3,"intensity":0.5,"pattern":"continuous","ttl_ms":9})",
       HapticDecodeError::duplicate_key, "level"},
      {R"({"v":1,"type":"haptic","seq":1,"level":2,"intensity":NaN,"pattern":"continuous","ttl_ms":9})",
       HapticDecodeError::syntax, "intensity"},
      {R"({"v":1,"type":"haptic","seq":01,"level":2,"intensity":0.5,"pattern":"continuous","ttl_ms":9})",
       HapticDecodeError::syntax, "seq"},
      {R"({"x":[[[[[[[[[[1]]]]]]]]]],"v":1})", HapticDecodeError::too_deep, ""},
      {"{\"v\":1,\"pad\":\"" + std::string(600, 'a') + "\"}", HapticDecodeError::too_long, ""},
  };
  for (const Case& c : cases) {
    HapticCommand cmd;
    const HapticDecodeResult r = decode(c.text, &cmd);
    EXPECT_EQ(r.error, c.error) << c.text << " -> " << to_string(r.error);
    EXPECT_EQ(std::string(r.field), c.field) << c.text;
  }
}

HapticCommand cue(std::uint32_t seq, HapticPatternKind p, std::uint32_t ttl_ms, double intensity = 0.7) {
  HapticCommand c;
  c.seq = seq;
  c.level = 2;
  c.intensity = intensity;
  c.pattern = p;
  c.period_ms = p == HapticPatternKind::pulse ? 250 : 0;
  c.ttl_ms = ttl_ms;
  return c;
}

constexpr std::uint64_t ms(std::uint64_t v) { return v * 1000; }

TEST(HapticPlayer, PulseIsOnForTheFirstHalfOfEachPeriod) {
  HapticPlayer p;
  const std::uint64_t t0 = ms(5000);
  ASSERT_EQ(p.on_command(cue(1, HapticPatternKind::pulse, 2000), t0).kind, HapticEvent::Kind::started);
  struct Step {
    std::uint64_t dt_ms;
    bool on;
  } steps[] = {{0, true}, {124, true}, {125, false}, {249, false}, {250, true}, {400, false}, {500, true}};
  for (const Step& s : steps) {
    const MotorOutput m = p.output(t0 + ms(s.dt_ms));
    EXPECT_EQ(m.on, s.on) << s.dt_ms;
    EXPECT_DOUBLE_EQ(m.duty, s.on ? 0.7 : 0.0) << s.dt_ms;
  }
}

TEST(HapticPlayer, TtlExpiryStopsTheMotorAndRefreshExtendsIt) {
  HapticPlayer p;
  p.on_command(cue(1, HapticPatternKind::continuous, 600), ms(0));
  EXPECT_EQ(p.update(ms(599)).kind, HapticEvent::Kind::none);
  EXPECT_TRUE(p.output(ms(599)).on);
  // A refresh with the same cue extends the ttl without a "started" event.
  EXPECT_EQ(p.on_command(cue(2, HapticPatternKind::continuous, 600), ms(500)).kind,
            HapticEvent::Kind::refreshed);
  EXPECT_EQ(p.update(ms(1099)).kind, HapticEvent::Kind::none);
  EXPECT_TRUE(p.output(ms(1099)).on);
  // The output is off at expiry even before update() runs.
  EXPECT_FALSE(p.output(ms(1100)).on);
  const HapticEvent e = p.update(ms(1100));
  EXPECT_EQ(e.kind, HapticEvent::Kind::stopped);
  EXPECT_EQ(e.reason, HapticOffReason::ttl_expired);
  EXPECT_FALSE(p.output(ms(1100)).on);
  char line[128];
  format_haptic_event(e, line, sizeof line);
  EXPECT_STREQ(line, "haptic off (ttl expired)");
  EXPECT_EQ(p.update(ms(2000)).kind, HapticEvent::Kind::none);
}

TEST(HapticPlayer, MalformedCommandsNeverLeaveAMotorOn) {
  const std::string bad[] = {
      "garbage", "{}",
      R"({"v":1,"type":"haptic","seq":9,"level":2,"intensity":2,"pattern":"pulse","period_ms":250,"ttl_ms":600})",
      std::string(1000, '{')};
  for (const std::string& b : bad) {
    HapticPlayer p;
    ASSERT_EQ(p.on_datagram(kGood.data(), kGood.size(), ms(10)).kind, HapticEvent::Kind::started);
    ASSERT_TRUE(p.output(ms(10)).on);
    const HapticEvent e = p.on_datagram(b.data(), b.size(), ms(20));
    EXPECT_EQ(e.kind, HapticEvent::Kind::stopped) << b;
    EXPECT_EQ(e.reason, HapticOffReason::malformed);
    EXPECT_NE(e.decode.error, HapticDecodeError::none);
    for (std::uint64_t t = 20; t < 1000; t += 10) EXPECT_FALSE(p.output(ms(t)).on);
    // While off, a malformed command is reported as rejected and nothing turns on.
    EXPECT_EQ(p.on_datagram(b.data(), b.size(), ms(30)).kind, HapticEvent::Kind::rejected);
    EXPECT_FALSE(p.output(ms(30)).on);
  }
  HapticPlayer p;
  p.on_datagram(kGood.data(), kGood.size(), 0);
  char line[128];
  const std::string wrong = R"({"v":1,"type":"haptic","seq":18,"level":"x","ttl_ms":5})";
  format_haptic_event(p.on_datagram(wrong.data(), wrong.size(), 1), line, sizeof line);
  EXPECT_STREQ(line, "haptic off (malformed: wrong_type level)");
}

TEST(HapticPlayer, LevelZeroStopsAndStaleSeqIsIgnoredWhilePlaying) {
  HapticPlayer p;
  p.on_command(cue(10, HapticPatternKind::continuous, 1000), 0);
  EXPECT_EQ(p.on_command(cue(9, HapticPatternKind::pulse, 1000), ms(1)).kind, HapticEvent::Kind::ignored);
  EXPECT_EQ(p.state().cue.pattern, HapticPatternKind::continuous);
  HapticCommand off = cue(11, HapticPatternKind::off, 100);
  off.level = 0;
  const HapticEvent e = p.on_command(off, ms(2));
  EXPECT_EQ(e.kind, HapticEvent::Kind::stopped);
  EXPECT_EQ(e.reason, HapticOffReason::level_zero);
  EXPECT_FALSE(p.output(ms(3)).on);
  // Once off, a restarted console (seq back to 0) is obeyed.
  EXPECT_EQ(p.on_command(cue(0, HapticPatternKind::continuous, 100), ms(4)).kind, HapticEvent::Kind::started);
  EXPECT_TRUE(p.output(ms(5)).on);
  // Wrap-around: 0 follows 0xFFFFFFFF.
  HapticPlayer w;
  w.on_command(cue(0xFFFFFFFFu, HapticPatternKind::continuous, 100), 0);
  EXPECT_EQ(w.on_command(cue(0, HapticPatternKind::pulse, 100), 1).kind, HapticEvent::Kind::started);
}

TEST(HapticPlayer, StartedEventFormatsTheCue) {
  HapticPlayer p;
  char line[128];
  format_haptic_event(p.on_datagram(kGood.data(), kGood.size(), 0), line, sizeof line);
  EXPECT_STREQ(line, "haptic level=2 pattern=pulse intensity=0.70 period_ms=250 ttl_ms=600");
}

}  // namespace
}  // namespace g2u::fw
