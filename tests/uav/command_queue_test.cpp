// CommandQueue: retries with confirmation, ACK matching, IN_PROGRESS, timeout, ordering, refusal.
#include "uav/mavlink/command_queue.hpp"

#include <gtest/gtest.h>

namespace g2u::mavlink {
namespace {

CommandLong cmd(std::uint16_t id) {
  CommandLong c;
  c.command = id;
  c.target_system = 1;
  c.target_component = 1;
  return c;
}

CommandAck ack(std::uint16_t id, std::uint8_t result) {
  CommandAck a;
  a.command = id;
  a.result = result;
  return a;
}

struct Step {
  TimeUs t_us;
  int ack_result;        ///< -1: none; else the ACK delivered before polling at t_us
  int expect_sent_conf;  ///< -1: nothing sent; else the confirmation of the transmission
  int expect_outcome;    ///< -1: not done; else static_cast<int>(CommandOutcome)
};

void run(const std::vector<Step>& steps) {
  CommandQueue q;  // defaults: 0.5 s retry, 4 attempts
  q.submit(cmd(kCmdComponentArmDisarm), 0);
  for (const Step& s : steps) {
    if (s.ack_result >= 0)
      q.on_ack(ack(kCmdComponentArmDisarm, static_cast<std::uint8_t>(s.ack_result)), s.t_us);
    std::vector<CommandLong> sent;
    std::vector<CommandResult> done;
    q.poll(s.t_us, sent, done);
    if (s.expect_sent_conf < 0) {
      EXPECT_TRUE(sent.empty()) << "t=" << s.t_us;
    } else {
      ASSERT_EQ(sent.size(), 1u) << "t=" << s.t_us;
      EXPECT_EQ(sent[0].confirmation, s.expect_sent_conf) << "t=" << s.t_us;
    }
    if (s.expect_outcome < 0) {
      EXPECT_TRUE(done.empty()) << "t=" << s.t_us;
    } else {
      ASSERT_EQ(done.size(), 1u) << "t=" << s.t_us;
      EXPECT_EQ(static_cast<int>(done[0].outcome), s.expect_outcome) << "t=" << s.t_us;
    }
  }
}

constexpr int kAccepted = static_cast<int>(CommandOutcome::accepted);
constexpr int kDenied = static_cast<int>(CommandOutcome::denied);
constexpr int kTimeout = static_cast<int>(CommandOutcome::timeout);

TEST(CommandQueue, RetriesThenTimesOut) {
  run({{0, -1, 0, -1},
       {499'999, -1, -1, -1},
       {500'000, -1, 1, -1},
       {1'000'000, -1, 2, -1},
       {1'500'000, -1, 3, -1},
       {1'999'999, -1, -1, -1},
       {2'000'000, -1, -1, kTimeout},
       {5'000'000, -1, -1, -1}});
}

TEST(CommandQueue, AckAcceptedAfterOneRetry) {
  run({{0, -1, 0, -1},
       {500'000, -1, 1, -1},
       {700'000, kResultAccepted, -1, kAccepted},
       {1'500'000, -1, -1, -1}});
}

TEST(CommandQueue, DeniedIsFinal) { run({{0, -1, 0, -1}, {100'000, kResultDenied, -1, kDenied}}); }

TEST(CommandQueue, InProgressWaitsWithoutResending) {
  run({{0, -1, 0, -1},
       {200'000, kResultInProgress, -1, -1},
       {5'000'000, -1, -1, -1},
       {6'000'000, kResultAccepted, -1, kAccepted}});
}

TEST(CommandQueue, InProgressTimesOut) {
  run({{0, -1, 0, -1},
       {200'000, kResultInProgress, -1, -1},
       {10'199'999, -1, -1, -1},
       {10'200'000, -1, -1, kTimeout}});
}

TEST(CommandQueue, OrderIsKeptAndOtherAcksIgnored) {
  CommandQueue q;
  const auto a = q.submit(cmd(kCmdComponentArmDisarm), 0);
  const auto b = q.submit(cmd(kCmdNavTakeoff), 0);
  std::vector<CommandLong> sent;
  std::vector<CommandResult> done;
  q.poll(0, sent, done);
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].command, kCmdComponentArmDisarm);
  EXPECT_FALSE(q.on_ack(ack(kCmdNavTakeoff, kResultAccepted), 10));  // not in flight yet
  EXPECT_TRUE(q.on_ack(ack(kCmdComponentArmDisarm, kResultAccepted), 20'000));
  sent.clear();
  q.poll(30'000, sent, done);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].ticket, a);
  EXPECT_EQ(done[0].latency_us, 20'000);
  EXPECT_EQ(done[0].attempts, 1);
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].command, kCmdNavTakeoff);
  EXPECT_TRUE(q.has_pending(kCmdNavTakeoff));
  q.fail_all(CommandOutcome::link_lost, 40'000);
  done.clear();
  q.poll(40'000, sent, done);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].ticket, b);
  EXPECT_EQ(done[0].outcome, CommandOutcome::link_lost);
  EXPECT_EQ(q.pending(), 0u);
}

TEST(CommandQueue, FullQueueRefuses) {
  CommandQueueParams p;
  p.max_queued = 2;
  CommandQueue q(p);
  q.submit(cmd(1), 0);
  q.submit(cmd(2), 0);
  const auto t = q.submit(cmd(3), 0);
  std::vector<CommandLong> sent;
  std::vector<CommandResult> done;
  q.poll(0, sent, done);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].ticket, t);
  EXPECT_EQ(done[0].outcome, CommandOutcome::queue_full);
  EXPECT_EQ(done[0].attempts, 0);
}

TEST(CommandQueue, DeadlineFollowsRetryPeriod) {
  CommandQueue q;
  EXPECT_EQ(q.next_deadline_us(), std::numeric_limits<TimeUs>::max());
  q.submit(cmd(kCmdNavLand), 100);
  EXPECT_EQ(q.next_deadline_us(), std::numeric_limits<TimeUs>::min());
  std::vector<CommandLong> sent;
  std::vector<CommandResult> done;
  q.poll(1000, sent, done);
  EXPECT_EQ(q.next_deadline_us(), 501'000);
}

}  // namespace
}  // namespace g2u::mavlink
