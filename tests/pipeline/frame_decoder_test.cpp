// Tests of the protocol v1 decoder: the docs/protocol.md example, every reject reason, limits, fuzzing.
#include "g2u/frame_decoder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace g2u {
// Readable names in gtest failure messages.
void PrintTo(RejectReason r, std::ostream* os) { *os << to_string(r); }
}  // namespace g2u

namespace {

using g2u::FrameDecoder;
using g2u::GloveFrame;
using g2u::ImuId;
using g2u::RejectReason;

// The example frame of docs/protocol.md.
const std::string kDesignExample =
    R"({"v":1, "glove":"G2U-01", "seq":1234, "t_us":123456789,
     "imu":{"wrist":{"acc":[0.01,-0.02,1.00],"gyr":[0.3,-0.1,0.0],"mag":[21.0,-3.5,-40.2]},
            "index":{"acc":[0.1,0.2,0.9],"gyr":[1,2,3]}, "middle":{"acc":[-0.5,0,0.8],"gyr":[-4.5,0,12]}},
     "bat_v":3.92, "btn":0})";

/// A valid frame with one substitution: `{IMU}` is replaced by the wrist entry, other fields fixed.
std::string frame_with(const std::string& imu_body, const std::string& extra = "") {
  return R"({"v":1,"glove":"G2U-01","seq":7,"t_us":1000,"imu":{)" + imu_body + "}" + extra + "}";
}
const std::string kWrist = R"("wrist":{"acc":[0,0,1],"gyr":[0,0,0]})";

TEST(FrameDecoder, AcceptsDesignExample) {
  FrameDecoder dec;
  GloveFrame f;
  ASSERT_EQ(dec.decode(kDesignExample, f), RejectReason::none) << dec.last_detail();
  EXPECT_TRUE(dec.last_detail().empty());
  EXPECT_EQ(f.glove_id, "G2U-01");
  EXPECT_EQ(f.seq, 1234u);
  EXPECT_EQ(f.t_us, 123456789u);
  EXPECT_DOUBLE_EQ(f.bat_v, 3.92);
  EXPECT_EQ(f.btn, 0u);
  EXPECT_TRUE(f.has(ImuId::wrist));
  EXPECT_TRUE(f.has(ImuId::index));
  EXPECT_TRUE(f.has(ImuId::middle));
  EXPECT_FALSE(f.has(ImuId::thumb));
  EXPECT_FALSE(f.has(ImuId::ring));
  EXPECT_FALSE(f.has(ImuId::little));
  const auto& w = f.imu[g2u::index_of(ImuId::wrist)];
  EXPECT_DOUBLE_EQ(w.acc_g.x, 0.01);
  EXPECT_DOUBLE_EQ(w.acc_g.y, -0.02);
  EXPECT_DOUBLE_EQ(w.acc_g.z, 1.0);
  EXPECT_DOUBLE_EQ(w.gyr_deg_s.x, 0.3);
  EXPECT_DOUBLE_EQ(w.mag_uT.z, -40.2);
  EXPECT_TRUE(w.has_mag);
  const auto& m = f.imu[g2u::index_of(ImuId::middle)];
  EXPECT_FALSE(m.has_mag);
  EXPECT_DOUBLE_EQ(m.acc_g.x, -0.5);
  EXPECT_DOUBLE_EQ(m.gyr_deg_s.z, 12.0);
  EXPECT_DOUBLE_EQ(f.imu[g2u::index_of(ImuId::index)].gyr_deg_s.y, 2.0);
}

TEST(FrameDecoder, OptionalFieldsDefaultAndUnknownFieldsAreIgnored) {
  FrameDecoder dec;
  GloveFrame f;
  // Decode a full frame first so stale values would show if the decoder forgot to reset them.
  ASSERT_EQ(dec.decode(kDesignExample, f), RejectReason::none);
  const std::string s = R"({"future":{"a":[1,2,{"b":null}]},"v":1,"glove":"g","seq":4294967295,)"
                        R"("t_us":18446744073709551615,"imu":{"wrist":{"temp_c":31.5,"acc":[0,0,1],)"
                        R"("gyr":[0,0,0]}},"rssi":-60})";
  ASSERT_EQ(dec.decode(s, f), RejectReason::none) << dec.last_detail();
  EXPECT_EQ(f.seq, 4294967295u);
  EXPECT_EQ(f.t_us, 18446744073709551615u);
  EXPECT_TRUE(std::isnan(f.bat_v));
  EXPECT_EQ(f.btn, 0u);
  EXPECT_EQ(f.present_mask, 1u);
  EXPECT_FALSE(f.imu[0].has_mag);
  // IMUs of the previous frame are cleared, not left behind.
  EXPECT_EQ(f.imu[g2u::index_of(ImuId::index)].acc_g, (g2u::Vec3{}));
}

TEST(FrameDecoder, AcceptsValuesAtTheLimits) {
  FrameDecoder dec;
  GloveFrame f;
  const std::string s =
      frame_with(R"("wrist":{"acc":[16,-16,16.0],"gyr":[2000,-2000,0],"mag":[4912,-4912,0]},)"
                 R"("thumb":{"acc":[0,0,1],"gyr":[0,0,0]},"ring":{"acc":[0,0,1],"gyr":[0,0,0]},)"
                 R"("little":{"acc":[1e0,-0.0,1E-3],"gyr":[0,0,0]})",
                 R"(,"bat_v":10,"btn":4294967295)");
  ASSERT_EQ(dec.decode(s, f), RejectReason::none) << dec.last_detail();
  EXPECT_EQ(f.present_mask, 0b110011u);
  EXPECT_EQ(f.btn, 4294967295u);
  EXPECT_DOUBLE_EQ(f.imu[0].mag_uT.y, -4912.0);
  EXPECT_DOUBLE_EQ(f.imu[g2u::index_of(ImuId::little)].acc_g.z, 1e-3);
}

struct RejectCase {
  const char* name;
  std::string datagram;
  RejectReason expected;
  const char* detail_contains;
};

std::vector<RejectCase> reject_cases() {
  const std::string w = kWrist;
  return {
      {"oversized", frame_with(w, R"(,"pad":")" + std::string(1400, 'x') + "\""), RejectReason::oversized,
       "longer"},
      {"empty", "", RejectReason::malformed_json, "empty"},
      {"truncated", frame_with(w).substr(0, 40), RejectReason::malformed_json, "frame"},
      {"trailing bytes", frame_with(w) + " {}", RejectReason::malformed_json, "trailing"},
      {"trailing garbage", frame_with(w) + "x", RejectReason::malformed_json, "frame"},
      {"bad syntax", R"({"v":1 "glove":"g"})", RejectReason::malformed_json, "frame"},
      {"not an object", "[1,2,3]", RejectReason::wrong_type, "expected an object"},
      {"version 2", R"({"v":2,"glove":"g","seq":1,"t_us":1,"imu":{)" + w + "}}", RejectReason::wrong_version,
       "v"},
      {"version negative", R"({"v":-1,"glove":"g","seq":1,"t_us":1,"imu":{)" + w + "}}",
       RejectReason::wrong_version, "v"},
      {"version string", R"({"v":"1","glove":"g","seq":1,"t_us":1,"imu":{)" + w + "}}",
       RejectReason::wrong_type, "v"},
      {"no v", R"({"glove":"g","seq":1,"t_us":1,"imu":{)" + w + "}}", RejectReason::missing_field, "v"},
      {"no seq", R"({"v":1,"glove":"g","t_us":1,"imu":{)" + w + "}}", RejectReason::missing_field, "seq"},
      {"no t_us", R"({"v":1,"glove":"g","seq":1,"imu":{)" + w + "}}", RejectReason::missing_field, "t_us"},
      {"no glove", R"({"v":1,"seq":1,"t_us":1,"imu":{)" + w + "}}", RejectReason::missing_field, "glove"},
      {"no imu", R"({"v":1,"glove":"g","seq":1,"t_us":1})", RejectReason::missing_field, "imu"},
      {"no gyr", frame_with(R"("wrist":{"acc":[0,0,1]})"), RejectReason::missing_field, "imu.wrist.gyr"},
      {"no acc", frame_with(R"("wrist":{"gyr":[0,0,1]})"), RejectReason::missing_field, "imu.wrist.acc"},
      {"seq string", R"({"v":1,"glove":"g","seq":"1","t_us":1,"imu":{)" + w + "}}", RejectReason::wrong_type,
       "seq"},
      {"seq fraction", R"({"v":1,"glove":"g","seq":1.5,"t_us":1,"imu":{)" + w + "}}",
       RejectReason::wrong_type, "seq"},
      {"glove number", R"({"v":1,"glove":7,"seq":1,"t_us":1,"imu":{)" + w + "}}", RejectReason::wrong_type,
       "glove"},
      {"imu array", R"({"v":1,"glove":"g","seq":1,"t_us":1,"imu":[]})", RejectReason::wrong_type, "imu"},
      {"wrist not object", frame_with(R"("wrist":[0,0,1])"), RejectReason::wrong_type, "imu.wrist"},
      {"acc not array", frame_with(R"("wrist":{"acc":1,"gyr":[0,0,0]})"), RejectReason::wrong_type,
       "imu.wrist.acc"},
      {"acc element string", frame_with(R"("wrist":{"acc":[0,"0",1],"gyr":[0,0,0]})"),
       RejectReason::wrong_type, "imu.wrist.acc"},
      {"mag null", frame_with(R"("wrist":{"acc":[0,0,1],"gyr":[0,0,0],"mag":null})"),
       RejectReason::wrong_type, "imu.wrist.mag"},
      {"bat_v string", frame_with(w, R"(,"bat_v":"3.9")"), RejectReason::wrong_type, "bat_v"},
      {"btn bool", frame_with(w, R"(,"btn":true)"), RejectReason::wrong_type, "btn"},
      {"no wrist", frame_with(R"("index":{"acc":[0,0,1],"gyr":[0,0,0]})"), RejectReason::missing_wrist,
       "wrist"},
      {"empty imu", frame_with(""), RejectReason::missing_wrist, "wrist"},
      {"unknown imu", frame_with(w + R"(,"pinky":{"acc":[0,0,1],"gyr":[0,0,0]})"), RejectReason::unknown_imu,
       "pinky"},
      {"acc 2 numbers", frame_with(R"("wrist":{"acc":[0,1],"gyr":[0,0,0]})"),
       RejectReason::wrong_array_length, "imu.wrist.acc: expected 3 numbers"},
      {"gyr 4 numbers", frame_with(R"("wrist":{"acc":[0,0,1],"gyr":[0,0,0,0]})"),
       RejectReason::wrong_array_length, "imu.wrist.gyr"},
      {"mag empty", frame_with(R"("wrist":{"acc":[0,0,1],"gyr":[0,0,0],"mag":[]})"),
       RejectReason::wrong_array_length, "imu.wrist.mag"},
      {"finger acc 2", frame_with(w + R"(,"index":{"acc":[0,1],"gyr":[0,0,0]})"),
       RejectReason::wrong_array_length, "imu.index.acc: expected 3 numbers"},
      {"acc overflow", frame_with(R"("wrist":{"acc":[0,0,1e400],"gyr":[0,0,0]})"), RejectReason::non_finite,
       "imu.wrist.acc"},
      {"gyr nan", frame_with(R"("wrist":{"acc":[0,0,1],"gyr":[nan,0,0]})"), RejectReason::non_finite,
       "imu.wrist.gyr"},
      {"gyr -inf", frame_with(R"("wrist":{"acc":[0,0,1],"gyr":[0,-inf,0]})"), RejectReason::non_finite,
       "imu.wrist.gyr"},
      {"mag Infinity", frame_with(R"("wrist":{"acc":[0,0,1],"gyr":[0,0,0],"mag":[Infinity,0,0]})"),
       RejectReason::non_finite, "mag"},
      {"bat_v NaN", frame_with(w, R"(,"bat_v":NaN)"), RejectReason::non_finite, "bat_v"},
      {"acc 16.001", frame_with(R"("wrist":{"acc":[0,0,16.001],"gyr":[0,0,0]})"), RejectReason::out_of_range,
       "imu.wrist.acc"},
      {"acc -17", frame_with(R"("wrist":{"acc":[-17,0,1],"gyr":[0,0,0]})"), RejectReason::out_of_range,
       "imu.wrist.acc"},
      {"gyr 2000.5", frame_with(w + R"(,"ring":{"acc":[0,0,1],"gyr":[0,2000.5,0]})"),
       RejectReason::out_of_range, "imu.ring.gyr"},
      {"mag 5000", frame_with(R"("wrist":{"acc":[0,0,1],"gyr":[0,0,0],"mag":[0,0,-5000]})"),
       RejectReason::out_of_range, "imu.wrist.mag"},
      {"seq 2^32", R"({"v":1,"glove":"g","seq":4294967296,"t_us":1,"imu":{)" + w + "}}",
       RejectReason::out_of_range, "seq"},
      {"seq negative", R"({"v":1,"glove":"g","seq":-1,"t_us":1,"imu":{)" + w + "}}",
       RejectReason::out_of_range, "seq"},
      {"t_us 2^64", R"({"v":1,"glove":"g","seq":1,"t_us":18446744073709551616,"imu":{)" + w + "}}",
       RejectReason::out_of_range, "t_us"},
      {"btn 2^32", frame_with(w, R"(,"btn":4294967296)"), RejectReason::out_of_range, "btn"},
      {"bat_v negative", frame_with(w, R"(,"bat_v":-0.1)"), RejectReason::out_of_range, "bat_v"},
      {"bat_v 12", frame_with(w, R"(,"bat_v":12)"), RejectReason::out_of_range, "bat_v"},
      {"duplicate seq", R"({"v":1,"glove":"g","seq":1,"seq":2,"t_us":1,"imu":{)" + w + "}}",
       RejectReason::duplicate_field, "seq"},
      {"duplicate wrist", frame_with(w + "," + w), RejectReason::duplicate_field, "imu.wrist"},
      {"duplicate acc", frame_with(R"("wrist":{"acc":[0,0,1],"acc":[0,0,1],"gyr":[0,0,0]})"),
       RejectReason::duplicate_field, "imu.wrist.acc"},
      {"glove empty", R"({"v":1,"glove":"","seq":1,"t_us":1,"imu":{)" + w + "}}", RejectReason::bad_glove_id,
       "glove"},
      {"glove space", R"({"v":1,"glove":"G 1","seq":1,"t_us":1,"imu":{)" + w + "}}",
       RejectReason::bad_glove_id, "glove"},
      {"glove escape", R"({"v":1,"glove":"G\u0000","seq":1,"t_us":1,"imu":{)" + w + "}}",
       RejectReason::bad_glove_id, "glove"},
      {"boot string", R"({"v":1,"glove":"g","seq":1,"t_us":1,"boot":"7","imu":{)" + w + "}}",
       RejectReason::wrong_type, "boot"},
      {"boot too wide", R"({"v":1,"glove":"g","seq":1,"t_us":1,"boot":4294967296,"imu":{)" + w + "}}",
       RejectReason::out_of_range, "boot"},
      {"boot twice", R"({"v":1,"glove":"g","seq":1,"t_us":1,"boot":1,"boot":2,"imu":{)" + w + "}}",
       RejectReason::duplicate_field, "boot"},
      {"glove too long",
       R"({"v":1,"glove":")" + std::string(33, 'g') + R"(","seq":1,"t_us":1,"imu":{)" + w + "}}",
       RejectReason::bad_glove_id, "glove"},
  };
}

TEST(FrameDecoder, EveryRejectReasonHasACase) {
  std::set<RejectReason> covered;
  for (const auto& c : reject_cases()) covered.insert(c.expected);
  // The decoder's reasons; those from unauthenticated on are the authentication's (glove_auth_test).
  for (std::size_t i = 1; i < static_cast<std::size_t>(RejectReason::unauthenticated); ++i) {
    EXPECT_TRUE(covered.count(static_cast<RejectReason>(i)) == 1)
        << "no test case for " << g2u::to_string(static_cast<RejectReason>(i));
  }
}

TEST(FrameDecoder, RejectsWithTheExpectedReasonAndDetail) {
  FrameDecoder dec;
  for (const auto& c : reject_cases()) {
    GloveFrame f;
    const RejectReason r = dec.decode(c.datagram, f);
    EXPECT_EQ(r, c.expected) << c.name << ": got " << g2u::to_string(r) << " (" << dec.last_detail() << ")";
    EXPECT_NE(dec.last_detail().find(c.detail_contains), std::string::npos)
        << c.name << ": detail \"" << dec.last_detail() << "\"";
  }
  // The decoder is reusable after any reject.
  GloveFrame f;
  EXPECT_EQ(dec.decode(kDesignExample, f), RejectReason::none);
  EXPECT_TRUE(dec.last_detail().empty());
}

TEST(FrameDecoder, ReadsTheBootCounterAndSkipsTheTag) {
  FrameDecoder dec;
  GloveFrame f;
  const std::string w = R"("wrist":{"acc":[0,0,1],"gyr":[0,0,0]})";
  ASSERT_EQ(dec.decode(R"({"v":1,"glove":"g","seq":1,"t_us":1,"imu":{)" + w + "}}", f), RejectReason::none);
  EXPECT_FALSE(f.has_boot);
  EXPECT_EQ(f.boot, 0u);
  ASSERT_EQ(dec.decode(R"({"v":1,"glove":"g","seq":1,"t_us":1,"imu":{)" + w +
                           R"(},"boot":4294967295,"mac":"00112233445566778899aabbccddeeff"})",
                       f),
            RejectReason::none)
      << dec.last_detail();
  EXPECT_TRUE(f.has_boot);
  EXPECT_EQ(f.boot, 4294967295u);
  // A frame without boot after one with it: the field does not linger.
  ASSERT_EQ(dec.decode(R"({"v":1,"glove":"g","seq":2,"t_us":2,"imu":{)" + w + "}}", f), RejectReason::none);
  EXPECT_FALSE(f.has_boot);
}

TEST(FrameDecoder, CustomLimits) {
  g2u::DecoderLimits lim;
  lim.max_abs_acc_g = 8.0;
  lim.max_datagram_bytes = 100;
  FrameDecoder dec(lim);
  GloveFrame f;
  EXPECT_EQ(dec.decode(frame_with(R"("wrist":{"acc":[0,0,8.5],"gyr":[0,0,0]})"), f),
            RejectReason::out_of_range);
  EXPECT_EQ(dec.decode(frame_with(R"("wrist":{"acc":[0,0,8],"gyr":[0,0,0]})"), f), RejectReason::none);
  EXPECT_EQ(dec.decode(kDesignExample, f), RejectReason::oversized);
}

TEST(RejectCounters, CountsByReasonAndTotalExcludesAccepted) {
  g2u::RejectCounters c;
  c.add(RejectReason::none);
  c.add(RejectReason::oversized);
  c.add(RejectReason::non_finite);
  c.add(RejectReason::non_finite);
  c.add(RejectReason::count);  // out of range: ignored
  EXPECT_EQ(c.total(), 3u);
  EXPECT_EQ(c.count(RejectReason::non_finite), 2u);
  EXPECT_EQ(c.count(RejectReason::none), 1u);
}

TEST(RejectReasonNames, AreDistinctSnakeCase) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < g2u::kRejectReasonCount; ++i) {
    const std::string n = g2u::to_string(static_cast<RejectReason>(i));
    EXPECT_NE(n, "unknown");
    for (char ch : n) EXPECT_TRUE((ch >= 'a' && ch <= 'z') || ch == '_') << n;
    names.insert(n);
  }
  EXPECT_EQ(names.size(), g2u::kRejectReasonCount);
  EXPECT_STREQ(g2u::to_string(RejectReason::malformed_json), "malformed_json");
  EXPECT_STREQ(g2u::to_string(RejectReason::count), "unknown");
}

/// An accepted frame must be fully inside the protocol limits.
void expect_frame_sane(const GloveFrame& f, const g2u::DecoderLimits& lim) {
  ASSERT_TRUE(f.has(ImuId::wrist));
  ASSERT_EQ(f.present_mask & ~0x3Fu, 0u);
  for (int i = 0; i < g2u::kImuCount; ++i) {
    const auto& s = f.imu[static_cast<std::size_t>(i)];
    ASSERT_TRUE(g2u::is_finite(s.acc_g) && g2u::is_finite(s.gyr_deg_s) && g2u::is_finite(s.mag_uT));
    for (double v : {s.acc_g.x, s.acc_g.y, s.acc_g.z}) ASSERT_LE(std::fabs(v), lim.max_abs_acc_g);
    for (double v : {s.gyr_deg_s.x, s.gyr_deg_s.y, s.gyr_deg_s.z})
      ASSERT_LE(std::fabs(v), lim.max_abs_gyr_deg_s);
    for (double v : {s.mag_uT.x, s.mag_uT.y, s.mag_uT.z}) ASSERT_LE(std::fabs(v), lim.max_abs_mag_uT);
  }
  ASSERT_TRUE(std::isnan(f.bat_v) || (f.bat_v >= 0.0 && f.bat_v <= lim.max_bat_v));
  ASSERT_FALSE(f.glove_id.empty());
  ASSERT_LE(f.glove_id.size(), lim.max_glove_id_chars);
}

TEST(FrameDecoder, FuzzRandomBytesNeverCrashOrEmitGarbage) {
  FrameDecoder dec;
  std::mt19937 rng(2024);
  std::uniform_int_distribution<int> len(0, 1500);
  std::uniform_int_distribution<int> byte(0, 255);
  int accepted = 0;
  for (int iter = 0; iter < 20000; ++iter) {
    std::string s(static_cast<std::size_t>(len(rng)), '\0');
    for (auto& ch : s) ch = static_cast<char>(byte(rng));
    GloveFrame f;
    if (dec.decode(s, f) == RejectReason::none) {
      ++accepted;
      expect_frame_sane(f, dec.limits());
    }
  }
  EXPECT_EQ(accepted, 0);
}

TEST(FrameDecoder, FuzzMutationsOfAValidFrameNeverEmitGarbage) {
  FrameDecoder dec;
  std::mt19937 rng(77);
  const std::string alphabet = "{}[]\":,-+.eE0123456789 naifINxyz\\u\t";
  std::uniform_int_distribution<std::size_t> pick(0, alphabet.size() - 1);
  std::uniform_int_distribution<int> op(0, 3);
  std::uniform_int_distribution<int> nmut(1, 6);
  int accepted = 0;
  int rejected = 0;
  std::vector<int> by_reason(g2u::kRejectReasonCount, 0);
  for (int iter = 0; iter < 50000; ++iter) {
    std::string s = kDesignExample;
    const int m = nmut(rng);
    for (int k = 0; k < m && !s.empty(); ++k) {
      std::uniform_int_distribution<std::size_t> pos(0, s.size() - 1);
      const std::size_t p = pos(rng);
      switch (op(rng)) {
        case 0:
          s[p] = alphabet[pick(rng)];
          break;  // replace
        case 1:
          s.insert(p, 1, alphabet[pick(rng)]);
          break;  // insert
        case 2:
          s.erase(p, 1);
          break;  // delete
        default:
          s.insert(p, s.substr(p, std::min<std::size_t>(8, s.size() - p)));
          break;  // repeat
      }
    }
    GloveFrame f;
    const RejectReason r = dec.decode(s, f);
    ++by_reason[static_cast<std::size_t>(r)];
    if (r == RejectReason::none) {
      ++accepted;
      expect_frame_sane(f, dec.limits());
    } else {
      ++rejected;
      ASSERT_FALSE(dec.last_detail().empty()) << "reject without detail: " << s;
    }
  }
  // The mutations must exercise both sides (otherwise the test proves nothing).
  EXPECT_GT(accepted, 100);
  EXPECT_GT(rejected, 10000);
  EXPECT_GT(by_reason[static_cast<std::size_t>(RejectReason::malformed_json)], 1000);
}

}  // namespace
