// Tests of the protocol v1 frame encoder: round trip through the console's decoder for every IMU
// layout, the worst case fits the datagram limit, fixed-point formatting, refusals.
#include "g2u_fw/frame_encoder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <string_view>

#include "g2u/frame_decoder.hpp"

namespace g2u::fw {
namespace {

std::string fixed(double v, int decimals, double limit) {
  char buf[32];
  const std::size_t n = format_fixed(v, decimals, limit, buf);
  return std::string(buf, n);
}

TEST(FormatFixed, Table) {
  struct Case {
    double v;
    int decimals;
    double limit;
    const char* want;
  } cases[] = {
      {0.0, 4, 16, "0.0000"},           {1.0, 4, 16, "1.0000"},       {-0.00004, 4, 16, "0.0000"},
      {-0.00005, 4, 16, "-0.0001"},     {0.12345, 4, 16, "0.1235"},   {-12.5, 2, 4912, "-12.50"},
      {99.0, 4, 16, "16.0000"},         {-1e9, 3, 2000, "-2000.000"}, {3.14159, 0, 10, "3"},
      {1999.9996, 3, 2000, "2000.000"}, {0.007, 2, 10, "0.01"},       {-0.004, 2, 10, "0.00"},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(fixed(c.v, c.decimals, c.limit), c.want) << c.v;
  }
}

FrameContent sample_content(std::uint8_t mask, bool mag) {
  FrameContent c;
  c.seq = 1234;
  c.t_us = 123456789;
  c.present_mask = mask;
  for (int s = 0; s < kMaxImus; ++s) {
    ImuReading& r = c.imu[static_cast<std::size_t>(s)];
    for (int i = 0; i < 3; ++i) {
      r.acc_g[static_cast<std::size_t>(i)] = 0.1 * (s + 1) - 0.05 * i;
      r.gyr_dps[static_cast<std::size_t>(i)] = -3.25 * (s + 1) + 7.5 * i;
      r.mag_uT[static_cast<std::size_t>(i)] = 12.5 * (i + 1) - 2.0 * s;
    }
    r.has_mag = mag;
  }
  c.bat_v = 3.921;
  c.btn = 1;
  return c;
}

// Every layout that contains the wrist (32 of them), with and without magnetometers.
TEST(FrameEncoder, RoundTripsThroughConsoleDecoderForEveryLayout) {
  g2u::FrameDecoder decoder;
  char buf[kMaxDatagramBytes];
  int checked = 0;
  for (unsigned mask = 0; mask <= kAllSlotsMask; ++mask) {
    if ((mask & 1u) == 0) continue;
    for (bool mag : {false, true}) {
      const FrameContent c = sample_content(static_cast<std::uint8_t>(mask), mag);
      EncodeError err = EncodeError::none;
      const std::size_t n = encode_frame("G2U-01", c, buf, sizeof buf, &err);
      ASSERT_GT(n, 0u) << to_string(err);
      g2u::GloveFrame f;
      const g2u::RejectReason r = decoder.decode(std::string_view(buf, n), f);
      ASSERT_EQ(r, g2u::RejectReason::none)
          << g2u::to_string(r) << " " << decoder.last_detail() << " in " << std::string(buf, n);
      EXPECT_EQ(f.glove_id, "G2U-01");
      EXPECT_EQ(f.seq, c.seq);
      EXPECT_EQ(f.t_us, c.t_us);
      EXPECT_EQ(f.present_mask, mask);
      EXPECT_NEAR(f.bat_v, 3.921, 1e-9);
      EXPECT_EQ(f.btn, 1u);
      for (int s = 0; s < kMaxImus; ++s) {
        if (((mask >> s) & 1u) == 0) continue;
        const ImuReading& in = c.imu[static_cast<std::size_t>(s)];
        const g2u::ImuSample& out = f.imu[static_cast<std::size_t>(s)];
        EXPECT_NEAR(out.acc_g.x, in.acc_g[0], 0.5e-4);
        EXPECT_NEAR(out.acc_g.z, in.acc_g[2], 0.5e-4);
        EXPECT_NEAR(out.gyr_deg_s.y, in.gyr_dps[1], 0.5e-3);
        EXPECT_EQ(out.has_mag, mag);
        if (mag) {
          EXPECT_NEAR(out.mag_uT.z, in.mag_uT[2], 0.5e-2);
        }
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 64);
}

// The largest frame the encoder can produce: longest id, widest counters, every IMU with mag,
// every number at its clamp limit with the sign. It must fit, decode, and match the bound.
TEST(FrameEncoder, WorstCaseFitsTheDatagramLimit) {
  FrameContent c;
  c.seq = 0xFFFFFFFFu;
  c.t_us = 0xFFFFFFFFFFFFFFFFull;
  c.present_mask = kAllSlotsMask;
  for (ImuReading& r : c.imu) {
    r.acc_g = {-1e9, -1e9, -1e9};
    r.gyr_dps = {-1e9, -1e9, -1e9};
    r.mag_uT = {-1e9, -1e9, -1e9};
    r.has_mag = true;
  }
  c.bat_v = 1e9;
  c.btn = 0xFFFFFFFFu;
  const std::string id(kMaxGloveIdChars, 'W');
  char buf[kMaxDatagramBytes];
  EncodeError err = EncodeError::none;
  const std::size_t n = encode_frame(id.c_str(), c, buf, sizeof buf, &err);
  ASSERT_GT(n, 0u) << to_string(err);
  EXPECT_LE(n, kMaxDatagramBytes);
  // "middle" and "little" are the longest names but a frame holds each name once, so the exact
  // worst case is a little shorter than the bound, which assumes six 6-letter names.
  EXPECT_LE(n, max_frame_bytes());
  EXPECT_GE(n + 12, max_frame_bytes());
  g2u::FrameDecoder decoder;
  g2u::GloveFrame f;
  const g2u::RejectReason r = decoder.decode(std::string_view(buf, n), f);
  EXPECT_EQ(r, g2u::RejectReason::none) << decoder.last_detail();
  EXPECT_DOUBLE_EQ(f.imu[0].acc_g.x, -kAccLimit_g);
  EXPECT_DOUBLE_EQ(f.imu[5].gyr_deg_s.z, -kGyrLimit_dps);
  EXPECT_DOUBLE_EQ(f.imu[3].mag_uT.y, -kMagLimit_uT);
}

TEST(FrameEncoder, RefusesRatherThanSendingBadFrames) {
  char buf[kMaxDatagramBytes];
  EncodeError err = EncodeError::none;
  FrameContent c = sample_content(0x0F, true);

  EXPECT_EQ(encode_frame("", c, buf, sizeof buf, &err), 0u);
  EXPECT_EQ(err, EncodeError::bad_glove_id);
  EXPECT_EQ(encode_frame("has space", c, buf, sizeof buf, &err), 0u);
  EXPECT_EQ(err, EncodeError::bad_glove_id);
  EXPECT_EQ(encode_frame("quote\"", c, buf, sizeof buf, &err), 0u);
  EXPECT_EQ(encode_frame(std::string(kMaxGloveIdChars + 1, 'a').c_str(), c, buf, sizeof buf, &err), 0u);
  EXPECT_EQ(err, EncodeError::bad_glove_id);

  EXPECT_EQ(encode_frame("G", c, buf, 100, &err), 0u);
  EXPECT_EQ(err, EncodeError::buffer_too_small);

  FrameContent no_wrist = c;
  no_wrist.present_mask = 0x0E;
  EXPECT_EQ(encode_frame("G", no_wrist, buf, sizeof buf, &err), 0u);
  EXPECT_EQ(err, EncodeError::no_wrist);

  FrameContent nan = c;
  nan.imu[2].gyr_dps[1] = std::nan("");
  EXPECT_EQ(encode_frame("G", nan, buf, sizeof buf, &err), 0u);
  EXPECT_EQ(err, EncodeError::non_finite);
  // A NaN in an absent slot or in an unsent magnetometer does not matter.
  nan.present_mask = 0x01;
  EXPECT_GT(encode_frame("G", nan, buf, sizeof buf, &err), 0u);
  FrameContent mag_nan = c;
  mag_nan.imu[0].mag_uT[0] = std::nan("");
  mag_nan.imu[0].has_mag = false;
  EXPECT_GT(encode_frame("G", mag_nan, buf, sizeof buf, &err), 0u);
}

TEST(FrameEncoder, OmitsAbsentBatteryAndMatchesTheDesignExampleShape) {
  FrameContent c;
  c.seq = 7;
  c.t_us = 1000;
  c.present_mask = slot_bit(ImuSlot::wrist);
  c.imu[0].acc_g = {0.01, -0.02, 1.0};
  c.imu[0].gyr_dps = {0.3, -0.1, 0.0};
  c.bat_v = -1.0;
  char buf[kMaxDatagramBytes];
  EncodeError err = EncodeError::none;
  const std::size_t n = encode_frame("G2U-01", c, buf, sizeof buf, &err);
  EXPECT_EQ(std::string(buf, n),
            "{\"v\":1,\"glove\":\"G2U-01\",\"seq\":7,\"t_us\":1000,\"imu\":{\"wrist\":{\"acc\":[0.0100,"
            "-0.0200,1.0000],\"gyr\":[0.300,-0.100,0.000]}},\"btn\":0}");
}

}  // namespace
}  // namespace g2u::fw
