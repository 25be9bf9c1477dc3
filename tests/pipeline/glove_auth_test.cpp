// Authenticated frames on the console (g2u/glove_auth.hpp, libsodium) against the glove's signer
// (g2u_fw/frame_signer.hpp, mbedTLS) and the documented vector; the anti-replay window.
#include "g2u/glove_auth.hpp"

#include <gtest/gtest.h>

#include <string>

#include "g2u_fw/frame_signer.hpp"
#include "glove_auth_vector.hpp"

namespace g2u {
namespace {

using test::kVectorFrame;
using test::kVectorKey;
using test::kVectorSigned;

GloveKey vector_key() { return *parse_glove_key(kVectorKey); }

std::string glove_signed(const GloveKey& k, std::uint32_t boot, const std::string& frame) {
  fw::GloveKey fk;
  std::copy(k.begin(), k.end(), fk.bytes);
  std::string buf = frame;
  buf.resize(frame.size() + fw::kSignatureOverheadChars);
  buf.resize(fw::sign_frame(fk, boot, buf.data(), frame.size(), buf.size()));
  return buf;
}

TEST(GloveAuthenticator, AcceptsTheDocumentedVectorAndSignsItTheSameWay) {
  const GloveAuthenticator auth(vector_key());
  EXPECT_EQ(auth.verify(kVectorSigned), RejectReason::none);
  EXPECT_EQ(auth.sign(kVectorFrame, 7), kVectorSigned);
}

TEST(GloveAuthenticator, AgreesWithTheGlovesSignerOnManyFrames) {
  // mbedTLS on the glove, libsodium here: two implementations of the same HMAC.
  GloveKey k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(i * 37 + 11);
  const GloveAuthenticator auth(k);
  for (std::uint32_t seq = 0; seq < 200; ++seq) {
    const std::string frame = R"({"v":1,"glove":"G","seq":)" + std::to_string(seq) + R"(,"t_us":)" +
                              std::to_string(seq * 5000ull) + R"(,"imu":{"wrist":{"acc":[0,0,1],"gyr":[)" +
                              std::to_string(seq % 7) + ",0,0]}}}";
    const std::string s = glove_signed(k, seq * 3u, frame);
    ASSERT_EQ(auth.verify(s), RejectReason::none) << s;
    EXPECT_EQ(auth.sign(frame, seq * 3u), s);
  }
}

TEST(GloveAuthenticator, EveryChangedByteFailsTheTag) {
  const GloveAuthenticator auth(vector_key());
  const std::string good = kVectorSigned;
  const std::size_t tag_at = good.size() - kGloveMacSuffixChars;
  for (std::size_t i = 0; i < good.size(); ++i) {
    std::string bad = good;
    bad[i] = static_cast<char>(bad[i] ^ 0x01);
    const RejectReason r = auth.verify(bad);
    EXPECT_NE(r, RejectReason::none) << "byte " << i;
    // Inside the signed part or the tag's hex digits: a wrong tag. In the suffix's fixed text: no tag.
    const bool hex_digit = i >= tag_at + 8 && i < tag_at + 8 + kGloveMacHexChars;
    if (i < tag_at || (hex_digit && std::isxdigit(static_cast<unsigned char>(bad[i])) &&
                       !std::isupper(static_cast<unsigned char>(bad[i]))))
      EXPECT_EQ(r, RejectReason::bad_mac) << "byte " << i;
  }
}

TEST(GloveAuthenticator, NamesWhatIsWrong) {
  const GloveAuthenticator auth(vector_key());
  EXPECT_EQ(auth.verify(kVectorFrame), RejectReason::unauthenticated) << "unsigned";
  EXPECT_EQ(auth.verify(""), RejectReason::unauthenticated);
  EXPECT_EQ(auth.verify(R"({,"mac":"b3f02df489514f54848a61430483a605"})"), RejectReason::bad_mac);
  std::string upper = kVectorSigned;
  upper[upper.size() - 3] = 'F';  // ...a605 -> ...a60F: one spelling per tag
  EXPECT_EQ(auth.verify(upper), RejectReason::unauthenticated);
  std::string spaced = kVectorSigned;
  spaced.insert(spaced.size() - 1, " ");
  EXPECT_EQ(auth.verify(spaced), RejectReason::unauthenticated) << "the tag must be the last bytes";
  std::string truncated = kVectorSigned;
  truncated.erase(truncated.size() - 4, 1);
  EXPECT_EQ(auth.verify(truncated), RejectReason::unauthenticated);
  GloveKey other = vector_key();
  other[0] ^= 0x80;
  EXPECT_EQ(GloveAuthenticator(other).verify(kVectorSigned), RejectReason::bad_mac) << "another key";
  EXPECT_THROW(auth.sign("[1]", 1), std::invalid_argument);
}

TEST(GloveKeyText, RoundTripsAndRefusesOtherLengths) {
  const GloveKey k = vector_key();
  EXPECT_EQ(glove_key_hex(k), kVectorKey);
  EXPECT_FALSE(parse_glove_key(std::string(kVectorKey).substr(1)));
  EXPECT_FALSE(parse_glove_key(std::string(kVectorKey) + "00"));
  EXPECT_FALSE(parse_glove_key("zz" + std::string(kVectorKey).substr(2)));
}

TEST(ReplayWindow, WithinABootSeqMustGrowButLateFramesPassOnce) {
  ReplayWindow w;
  EXPECT_EQ(w.admit(5, 100), RejectReason::none);
  EXPECT_TRUE(w.take_new_boot());
  EXPECT_FALSE(w.take_new_boot()) << "once";
  EXPECT_EQ(w.admit(5, 100), RejectReason::replayed) << "the same frame again";
  EXPECT_EQ(w.admit(5, 103), RejectReason::none);
  EXPECT_EQ(w.admit(5, 101), RejectReason::none) << "late, not seen";
  EXPECT_EQ(w.admit(5, 101), RejectReason::replayed) << "late, seen";
  EXPECT_EQ(w.admit(5, 103 - 63), RejectReason::none) << "at the window's edge";
  EXPECT_EQ(w.admit(5, 103 - 64), RejectReason::replayed) << "beyond it";
  EXPECT_EQ(w.admit(5, 1000), RejectReason::none) << "a gap";
  EXPECT_EQ(w.admit(5, 999), RejectReason::none)
      << "a bitmap reset by a long step still admits the newly late";
  EXPECT_EQ(w.admit(5, 103), RejectReason::replayed);
  EXPECT_FALSE(w.take_new_boot());
  EXPECT_EQ(w.newest()->seq, 1000u);
}

TEST(ReplayWindow, ANewBootStartsAfreshAnOldOneIsRefused) {
  ReplayWindow w;
  ASSERT_EQ(w.admit(5, 100), RejectReason::none);
  (void)w.take_new_boot();
  EXPECT_EQ(w.admit(6, 0), RejectReason::none) << "the glove powered up again";
  EXPECT_TRUE(w.take_new_boot());
  EXPECT_EQ(w.admit(5, 101), RejectReason::replayed) << "a frame of the previous boot";
  EXPECT_EQ(w.admit(6, 1), RejectReason::none);
  EXPECT_EQ(w.newest()->boot, 6u);
}

TEST(ReplayWindow, ResumesAfterTheSavedMark) {
  ReplayWindow w(ReplayMark{9, 500});
  EXPECT_EQ(w.newest()->seq, 500u);
  EXPECT_EQ(w.admit(8, 900), RejectReason::replayed) << "an older boot";
  EXPECT_EQ(w.admit(9, 500), RejectReason::replayed) << "the mark itself";
  EXPECT_EQ(w.admit(9, 420), RejectReason::replayed) << "before the mark";
  EXPECT_EQ(w.admit(9, 501), RejectReason::none);
  EXPECT_FALSE(w.take_new_boot()) << "the same boot as saved";
  ReplayWindow fresh(ReplayMark{9, 500});
  EXPECT_EQ(fresh.admit(10, 0), RejectReason::none);
  EXPECT_TRUE(fresh.take_new_boot());
}

TEST(RejectReasonNames, TheAuthenticationsAreStable) {
  EXPECT_STREQ(to_string(RejectReason::unauthenticated), "unauthenticated");
  EXPECT_STREQ(to_string(RejectReason::bad_mac), "bad_mac");
  EXPECT_STREQ(to_string(RejectReason::replayed), "replayed");
}

}  // namespace
}  // namespace g2u
