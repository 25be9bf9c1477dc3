// COMMAND_LONG delivery: one command in flight at a time, re-sent until its COMMAND_ACK or timeout.
//
// Pure and clock-free: time comes in as now_us. Commands go out in submission order (arm before
// takeoff), so a command never overtakes one the vehicle has not answered yet.
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "g2u/types.hpp"
#include "uav/mavlink/messages.hpp"

namespace g2u::mavlink {

/// How a command ended.
enum class CommandOutcome : std::uint8_t {
  accepted,              ///< ACK MAV_RESULT_ACCEPTED
  temporarily_rejected,  ///< ACK 1
  denied,                ///< ACK 2
  unsupported,           ///< ACK 3
  failed,                ///< ACK 4, or any other final result
  timeout,               ///< no final ACK after max_attempts sends (or in_progress_timeout_us)
  no_link,               ///< refused: no vehicle link when submitted
  link_lost,             ///< the link dropped while it was pending
  queue_full,            ///< refused: max_queued commands already pending
  invalid,               ///< refused: a non-finite or out-of-range parameter
};
const char* to_string(CommandOutcome o);

struct CommandResult {
  std::uint32_t ticket = 0;   ///< as returned by submit()
  std::uint16_t command = 0;  ///< MAV_CMD
  CommandOutcome outcome = CommandOutcome::timeout;
  std::uint8_t mav_result = 255;  ///< the ACK's MAV_RESULT; 255 when none arrived
  int attempts = 0;               ///< transmissions (confirmation 0..attempts-1)
  TimeUs latency_us = 0;          ///< first transmission to completion; 0 when never sent
  std::string reason;  ///< refused: the autopilot's warnings sent with it (GcsProtocol), "; "-joined
};

struct CommandQueueParams {
  TimeUs retry_period_us = 500'000;            ///< re-send when no ACK within this; default 0.5 s
  int max_attempts = 4;                        ///< transmissions before `timeout`; default 4 (~2 s)
  TimeUs in_progress_timeout_us = 10'000'000;  ///< wait for the final ACK after MAV_RESULT 5; 10 s
  std::size_t max_queued = 8;                  ///< pending commands (in flight + waiting); default 8
};

class CommandQueue {
 public:
  explicit CommandQueue(CommandQueueParams p = {}) : params_(p) {}

  /// Queues c (its confirmation field is managed here). Returns a ticket (> 0). When refused
  /// (queue full) the result is reported by the next poll().
  std::uint32_t submit(const CommandLong& c, TimeUs now_us);
  /// Refuses a command without queueing it (e.g. no link); reported by the next poll().
  std::uint32_t refuse(std::uint16_t command, CommandOutcome why);
  /// An ACK from the vehicle: completes the in-flight command when the command ids match.
  /// Returns true when it matched.
  bool on_ack(const CommandAck& ack, TimeUs now_us);
  /// Appends to `to_send` what must be transmitted now, and to `done` every completed command.
  void poll(TimeUs now_us, std::vector<CommandLong>& to_send, std::vector<CommandResult>& done);
  /// Completes every pending command with `why` (reported by the next poll()).
  void fail_all(CommandOutcome why, TimeUs now_us);

  bool has_pending(std::uint16_t command) const;
  std::size_t pending() const { return queue_.size(); }
  /// When poll() next has something to do; INT64_MAX when idle.
  TimeUs next_deadline_us() const;
  void reset();

 private:
  struct Pending {
    std::uint32_t ticket = 0;
    CommandLong cmd;
    int attempts = 0;
    TimeUs first_sent_us = 0;
    TimeUs last_sent_us = 0;
    bool in_progress = false;  ///< MAV_RESULT_IN_PROGRESS received; wait without re-sending
  };
  void complete(const Pending& p, CommandOutcome o, std::uint8_t mav_result, TimeUs now_us);

  CommandQueueParams params_;
  std::deque<Pending> queue_;  ///< front is in flight once attempts > 0
  std::vector<CommandResult> done_;
  std::uint32_t next_ticket_ = 1;
};

}  // namespace g2u::mavlink
