// Which glove datagrams are authentic (app/glove_gate.hpp) and where the pairing is kept
// (app/glove_pairing.hpp): the gate's verdicts, its alarm text, the pairing file and its mode.
#include "app/glove_gate.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "app/files.hpp"
#include "app/glove_pairing.hpp"
#include "g2u/frame_decoder.hpp"

namespace g2u::app {
namespace {

constexpr TimeUs kS = 1'000'000;
const std::string kFrame =
    R"({"v":1,"glove":"G2U-01","seq":SEQ,"t_us":1,"imu":{"wrist":{"acc":[0,0,1],"gyr":[0,0,0]}}})";

GlovePairing pairing() {
  GlovePairing p;
  p.glove_id = "G2U-01";
  for (std::size_t i = 0; i < p.key.size(); ++i) p.key[i] = static_cast<std::uint8_t>(i);
  return p;
}

std::string frame(std::uint32_t seq) {
  std::string f = kFrame;
  f.replace(f.find("SEQ"), 3, std::to_string(seq));
  return f;
}

/// What the engine does with a datagram: tag, decode, order.
RejectReason pass(GloveGate& gate, const std::string& datagram, TimeUs now, const std::string& from = "a:1") {
  if (const RejectReason r = gate.check_tag(datagram, from, now); r != RejectReason::none) return r;
  FrameDecoder dec;
  GloveFrame f;
  if (const RejectReason r = dec.decode(datagram, f); r != RejectReason::none) return r;
  return gate.check_order(f, from, now);
}

TEST(GloveGate, WithoutAPairingEverythingPasses) {
  GloveGate gate;
  EXPECT_FALSE(gate.required());
  EXPECT_EQ(gate.paired_id(), "");
  EXPECT_EQ(pass(gate, frame(1), 0), RejectReason::none);
  EXPECT_EQ(pass(gate, frame(1), 0), RejectReason::none) << "replay is the sequence tracker's business then";
  EXPECT_EQ(gate.refused(), 0u);
  EXPECT_FALSE(gate.on_tick(100 * kS));
}

TEST(GloveGate, WithAPairingOnlySignedFreshFramesPass) {
  const GlovePairing p = pairing();
  GloveGate gate(p);
  const GloveAuthenticator signer(p.key);
  EXPECT_TRUE(gate.required());
  EXPECT_EQ(gate.paired_id(), "G2U-01");
  EXPECT_EQ(pass(gate, frame(1), 0), RejectReason::unauthenticated);
  EXPECT_EQ(pass(gate, signer.sign(frame(1), 3), 0), RejectReason::none);
  EXPECT_TRUE(gate.take_new_boot());
  EXPECT_EQ(pass(gate, signer.sign(frame(1), 3), 0), RejectReason::replayed);
  EXPECT_EQ(pass(gate, signer.sign(frame(2), 2), 0), RejectReason::replayed) << "an older boot";
  GloveKey other = p.key;
  other[5] ^= 1;
  EXPECT_EQ(pass(gate, GloveAuthenticator(other).sign(frame(9), 3), 0), RejectReason::bad_mac);
  // Signed without a boot counter: authentic but not orderable.
  std::string no_boot = signer.sign(frame(10), 3);
  no_boot.replace(no_boot.find(R"(,"boot":3)"), 9, "");
  EXPECT_EQ(pass(gate, no_boot, 0), RejectReason::bad_mac) << "removing boot breaks the tag";
  EXPECT_EQ(
      pass(
          gate,
          signer.sign(
              R"({"v":1,"glove":"G2U-01","seq":11,"t_us":1,"imu":{"wrist":{"acc":[0,0,1],"gyr":[0,0,0]}},"boot":3})",
              3),
          0),
      RejectReason::duplicate_field)
      << "the decoder still has its say";
  EXPECT_EQ(gate.refused(), 5u);
  EXPECT_EQ(gate.mark()->boot, 3u);
  EXPECT_EQ(gate.mark()->seq, 1u);
}

TEST(GloveGate, ASignedFrameWithoutBootIsUnauthenticated) {
  const GlovePairing p = pairing();
  GloveGate gate(p);
  GloveFrame f;
  f.glove_id = "G2U-01";
  EXPECT_EQ(gate.check_order(f, "a:1", 0), RejectReason::unauthenticated);
  f.has_boot = true;
  EXPECT_EQ(gate.check_order(f, "a:1", 0), RejectReason::none);
}

TEST(GloveGate, TheAlarmTextGrowsByKindOnlyAndClearsAfterQuiet) {
  const GlovePairing p = pairing();
  GloveGate gate(p);
  (void)pass(gate, frame(1), 1 * kS, "10.0.0.9:4000");
  const std::string first = gate.alarm_message();
  EXPECT_NE(first.find("without an authentication tag"), std::string::npos) << first;
  EXPECT_NE(first.find("10.0.0.9:4000"), std::string::npos) << first;
  EXPECT_NE(first.find("G2U-01"), std::string::npos) << first;
  (void)pass(gate, frame(2), 2 * kS, "10.0.0.7:1");
  EXPECT_EQ(gate.alarm_message(), first) << "same kind, another sender: the same text (no event flood)";
  GloveKey other = p.key;
  other[0] ^= 1;
  (void)pass(gate, GloveAuthenticator(other).sign(frame(3), 1), 3 * kS);
  EXPECT_NE(gate.alarm_message().find("forged"), std::string::npos);
  EXPECT_FALSE(gate.on_tick(3 * kS + GloveGate::kAlarmForgetUs - 1));
  EXPECT_TRUE(gate.on_tick(3 * kS + GloveGate::kAlarmForgetUs));
  EXPECT_FALSE(gate.on_tick(20 * kS)) << "once";
  (void)pass(gate, frame(4), 21 * kS, "10.0.0.8:2");
  EXPECT_EQ(gate.alarm_message().find("forged"), std::string::npos) << "a new alarm starts afresh";
  EXPECT_NE(gate.alarm_message().find("10.0.0.8:2"), std::string::npos);
}

class PairingFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("g2u-pairing-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path() const { return pairing_path(dir_.string(), "ana"); }
  std::filesystem::path dir_;
};

TEST_F(PairingFile, RoundTripsWithMode0600) {
  EXPECT_FALSE(load_pairing(path())) << "absent: not paired";
  GlovePairing p = pairing();
  p.resume = ReplayMark{1797000000u, 4294967295u};
  save_pairing(path(), p);
  struct stat st {};
  ASSERT_EQ(::stat(path().c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  const auto back = load_pairing(path());
  ASSERT_TRUE(back);
  EXPECT_EQ(back->glove_id, "G2U-01");
  EXPECT_EQ(back->key, p.key);
  ASSERT_TRUE(back->resume);
  EXPECT_EQ(back->resume->boot, 1797000000u);
  EXPECT_EQ(back->resume->seq, 4294967295u);
}

TEST_F(PairingFile, RefusesAFileOthersMayRead) {
  save_pairing(path(), pairing());
  ::chmod(path().c_str(), 0644);
  try {
    (void)load_pairing(path());
    FAIL() << "accepted a key readable by others";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("chmod 600"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find(glove_key_hex(pairing().key)), std::string::npos) << "never the key";
  }
}

TEST_F(PairingFile, NamesWhatIsWrongInABadFile) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"[]", "not a JSON object"},
      {"{", "not a JSON object"},
      {R"({"key":"00"})", "\"glove\""},
      {R"({"glove":"G"})", "\"key\" missing"},
      {R"({"glove":"G","key":"00"})", "64 hex digits"},
      {R"({"glove":"G","key":")" + std::string(64, '0') + R"(","resume":{"boot":-1,"seq":0}})",
       "resume.boot"},
      {R"({"glove":"G","key":")" + std::string(64, '0') + R"(","resume":{"boot":1,"seq":4294967296}})",
       "resume.seq"},
  };
  for (const auto& [text, expect] : cases) {
    write_secret_file(path(), text);
    try {
      (void)load_pairing(path());
      ADD_FAILURE() << "accepted " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << text << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(path()), std::string::npos) << "names the file";
    }
  }
}

TEST(GloveKeyGeneration, KeysDiffer) { EXPECT_NE(generate_glove_key(), generate_glove_key()); }

}  // namespace
}  // namespace g2u::app
