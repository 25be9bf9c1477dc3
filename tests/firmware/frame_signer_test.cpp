// Authenticated frames on the glove (g2u_fw/frame_signer.hpp, mbedTLS): the documented test vector
// (docs/protocol.md, "Authenticated frames"), the glove core's signed frames and the refusals.
#include "g2u_fw/frame_signer.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "g2u_fw/glove_core.hpp"
#include "glove_auth_vector.hpp"

namespace g2u::fw {
namespace {

using test::kVectorFrame;
using test::kVectorKey;
using test::kVectorSigned;

std::string sign(const GloveKey& k, std::uint32_t boot, const std::string& frame, std::size_t extra = 64) {
  std::string buf = frame;
  buf.resize(frame.size() + kSignatureOverheadChars + extra);
  const std::size_t n = sign_frame(k, boot, buf.data(), frame.size(), buf.size());
  buf.resize(n);
  return buf;
}

TEST(FrameSigner, ReproducesTheDocumentedVector) {
  GloveKey k;
  ASSERT_TRUE(parse_glove_key(kVectorKey, &k));
  EXPECT_EQ(sign(k, 7, kVectorFrame), kVectorSigned);
}

TEST(FrameSigner, TheTagDependsOnKeyBootAndEveryByte) {
  GloveKey k;
  ASSERT_TRUE(parse_glove_key(kVectorKey, &k));
  const std::string base = sign(k, 7, kVectorFrame);
  GloveKey other = k;
  other.bytes[31] ^= 1;
  EXPECT_NE(sign(other, 7, kVectorFrame), base);
  EXPECT_NE(sign(k, 8, kVectorFrame).substr(base.size() - 34), base.substr(base.size() - 34));
  std::string changed = kVectorFrame;
  changed[40] = changed[40] == '1' ? '2' : '1';
  EXPECT_NE(sign(k, 7, changed).substr(changed.size() + 9), base.substr(changed.size() + 9));
}

TEST(FrameSigner, BootIsWrittenInFullAndTheSignedWorstCaseFits) {
  GloveKey k;
  const std::string s = sign(k, 4294967295u, "{}", 0);
  EXPECT_EQ(s.rfind(R"({,"boot":4294967295,"mac":")", 0), 0u) << s;
  EXPECT_EQ(s.size(), 2 + kSignatureOverheadChars);
  static_assert(max_frame_bytes() + kSignatureOverheadChars <= kMaxDatagramBytes);
}

TEST(FrameSigner, RefusesWhatItCannotSign) {
  GloveKey k;
  char buf[256] = R"({"v":1})";
  EXPECT_EQ(sign_frame(k, 1, buf, 7, 7 + kSignatureOverheadChars - 1), 0u) << "no room";
  EXPECT_STREQ(buf, R"({"v":1})") << "untouched when refused";
  EXPECT_EQ(sign_frame(k, 1, buf, 6, sizeof buf), 0u) << "does not end in }";
  EXPECT_EQ(sign_frame(k, 1, nullptr, 7, sizeof buf), 0u);
  EXPECT_EQ(sign_frame(k, 1, buf, 1, sizeof buf), 0u) << "too short";
}

TEST(FrameSigner, ParsesKeysOfExactly64HexDigits) {
  GloveKey k;
  EXPECT_TRUE(parse_glove_key(kVectorKey, &k));
  EXPECT_EQ(k.bytes[0], 0x00);
  EXPECT_EQ(k.bytes[31], 0x1f);
  std::string upper = kVectorKey;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  GloveKey u;
  EXPECT_TRUE(parse_glove_key(upper.c_str(), &u));
  EXPECT_EQ(std::memcmp(u.bytes, k.bytes, kGloveKeyBytes), 0);
  GloveKey untouched;
  untouched.bytes[0] = 0xAA;
  EXPECT_FALSE(parse_glove_key(std::string(kVectorKey).substr(0, 63).c_str(), &untouched));
  EXPECT_FALSE(parse_glove_key((std::string(kVectorKey) + "0").c_str(), &untouched));
  EXPECT_FALSE(parse_glove_key(("g" + std::string(kVectorKey).substr(1)).c_str(), &untouched));
  EXPECT_FALSE(parse_glove_key(nullptr, &untouched));
  EXPECT_EQ(untouched.bytes[0], 0xAA);
}

TEST(GloveCoreSigning, EveryFrameCarriesBootAndTagWhenSigning) {
  GloveCoreParams p;
  p.sign = true;
  ASSERT_TRUE(parse_glove_key(kVectorKey, &p.key));
  p.boot = 12;
  GloveCore core(p);
  std::array<ImuReading, kMaxImus> raw{};
  for (auto& r : raw) r.acc_g = {0.0, 0.0, 1.0};
  char out[kMaxDatagramBytes];
  for (int i = 0; i < 3; ++i) {
    const SampleResult r =
        core.sample(1000 + 5000u * static_cast<unsigned>(i), raw, 0x0F, false, out, sizeof out);
    ASSERT_GT(r.len, 0u) << to_string(r.error);
    const std::string s(out, r.len);
    EXPECT_NE(s.find(R"(,"boot":12,"mac":")"), std::string::npos) << s;
    EXPECT_EQ(s.substr(s.size() - 2), "\"}");
    // The tag is the one the signer gives the same frame unsigned.
    const std::string unsigned_frame = s.substr(0, s.find(R"(,"boot":)")) + "}";
    EXPECT_EQ(sign(p.key, 12, unsigned_frame), s);
  }
}

}  // namespace
}  // namespace g2u::fw
