// StatustextAssembler: single texts, chunked texts (as PX4 splits them), gaps and timeouts.
#include "uav/mavlink/statustext.hpp"

#include <gtest/gtest.h>

namespace g2u::mavlink {
namespace {

Statustext chunk(std::string_view text, std::uint16_t id, std::uint8_t seq, std::uint8_t severity = 4) {
  Statustext m;
  m.severity = severity;
  m.set_text(text);
  m.id = id;
  m.chunk_seq = seq;
  return m;
}

TEST(Statustext, SingleMessageComesOutAtOnce) {
  StatustextAssembler a;
  std::vector<AutopilotText> out;
  a.add(chunk("PreArm: Need Position Estimate", 0, 0, 2), 5, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].text, "PreArm: Need Position Estimate");
  EXPECT_EQ(out[0].severity, 2);
  EXPECT_EQ(out[0].now_us, 5);
  EXPECT_FALSE(out[0].incomplete);
}

TEST(Statustext, ChunksOfOneIdAreJoined) {
  // PX4's 51-character refusal: 50 characters, then the last one NUL-terminated.
  const std::string text = "Arming denied: Resolve system health failures first";
  ASSERT_EQ(text.size(), 51u);
  StatustextAssembler a;
  std::vector<AutopilotText> out;
  a.add(chunk(std::string_view(text).substr(0, 50), 9, 0), 10, out);
  EXPECT_TRUE(out.empty()) << "a full 50-character chunk is not the end";
  a.add(chunk(std::string_view(text).substr(50), 9, 1), 11, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].text, text);
  EXPECT_FALSE(out[0].incomplete);
  EXPECT_EQ(a.next_deadline_us(), std::numeric_limits<TimeUs>::max());
}

TEST(Statustext, TrailingWhitespaceIsDropped) {
  // Seen from PX4 v1.15.4 SITL: "Arming denied: Resolve system health failures first\t".
  StatustextAssembler a;
  std::vector<AutopilotText> out;
  a.add(chunk("Preflight Fail: ekf2 missing data\n", 0, 0), 1, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].text, "Preflight Fail: ekf2 missing data");
}

TEST(Statustext, MissingChunkIsMarkedAndRepeatsIgnored) {
  StatustextAssembler a;
  std::vector<AutopilotText> out;
  const std::string fifty(50, 'a');
  a.add(chunk(fifty, 3, 0), 1, out);
  a.add(chunk(fifty, 3, 0), 2, out);  // repeated: ignored
  a.add(chunk("end", 3, 2), 3, out);  // chunk 1 lost
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].text, fifty + "...end");
  EXPECT_TRUE(out[0].incomplete);
}

TEST(Statustext, ANewTextFlushesAPendingOne) {
  StatustextAssembler a;
  std::vector<AutopilotText> out;
  const std::string fifty(50, 'b');
  a.add(chunk(fifty, 4, 0), 1, out);
  a.add(chunk("other", 0, 0), 2, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].text, fifty);
  EXPECT_EQ(out[1].text, "other");
}

TEST(Statustext, ExactMultipleOfFiftyEndsByTimeout) {
  StatustextAssembler a;
  std::vector<AutopilotText> out;
  const std::string fifty(50, 'c');
  a.add(chunk(fifty, 5, 0), 100, out);
  a.add(chunk(fifty, 5, 1), 200, out);
  EXPECT_EQ(a.next_deadline_us(), 200 + StatustextAssembler::kChunkTimeoutUs);
  a.poll(200 + StatustextAssembler::kChunkTimeoutUs - 1, out);
  EXPECT_TRUE(out.empty());
  a.poll(200 + StatustextAssembler::kChunkTimeoutUs, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].text, fifty + fifty);
}

}  // namespace
}  // namespace g2u::mavlink
