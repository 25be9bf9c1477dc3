// COMMAND_LONG retry/ACK state machine (see command_queue.hpp).
#include "uav/mavlink/command_queue.hpp"

#include <limits>

namespace g2u::mavlink {

const char* to_string(CommandOutcome o) {
  switch (o) {
    case CommandOutcome::accepted:
      return "accepted";
    case CommandOutcome::temporarily_rejected:
      return "temporarily_rejected";
    case CommandOutcome::denied:
      return "denied";
    case CommandOutcome::unsupported:
      return "unsupported";
    case CommandOutcome::failed:
      return "failed";
    case CommandOutcome::timeout:
      return "timeout";
    case CommandOutcome::no_link:
      return "no_link";
    case CommandOutcome::link_lost:
      return "link_lost";
    case CommandOutcome::queue_full:
      return "queue_full";
    case CommandOutcome::invalid:
      return "invalid";
  }
  return "failed";
}

namespace {
CommandOutcome outcome_of(std::uint8_t mav_result) {
  switch (mav_result) {
    case kResultAccepted:
      return CommandOutcome::accepted;
    case kResultTemporarilyRejected:
      return CommandOutcome::temporarily_rejected;
    case kResultDenied:
      return CommandOutcome::denied;
    case kResultUnsupported:
      return CommandOutcome::unsupported;
    default:
      return CommandOutcome::failed;
  }
}
}  // namespace

std::uint32_t CommandQueue::submit(const CommandLong& c, TimeUs /*now_us*/) {
  if (queue_.size() >= params_.max_queued) return refuse(c.command, CommandOutcome::queue_full);
  Pending p;
  p.ticket = next_ticket_++;
  p.cmd = c;
  queue_.push_back(p);
  return p.ticket;
}

std::uint32_t CommandQueue::refuse(std::uint16_t command, CommandOutcome why) {
  CommandResult r;
  r.ticket = next_ticket_++;
  r.command = command;
  r.outcome = why;
  done_.push_back(r);
  return r.ticket;
}

void CommandQueue::complete(const Pending& p, CommandOutcome o, std::uint8_t mav_result, TimeUs now_us) {
  CommandResult r;
  r.ticket = p.ticket;
  r.command = p.cmd.command;
  r.outcome = o;
  r.mav_result = mav_result;
  r.attempts = p.attempts;
  r.latency_us = p.attempts > 0 ? now_us - p.first_sent_us : 0;
  done_.push_back(r);
}

bool CommandQueue::on_ack(const CommandAck& ack, TimeUs now_us) {
  if (queue_.empty() || queue_.front().attempts == 0) return false;
  Pending& p = queue_.front();
  if (ack.command != p.cmd.command) return false;
  if (ack.result == kResultInProgress) {
    p.in_progress = true;
    p.last_sent_us = now_us;  // the in-progress timeout runs from the latest progress report
    return true;
  }
  complete(p, outcome_of(ack.result), ack.result, now_us);
  queue_.pop_front();
  return true;
}

void CommandQueue::poll(TimeUs now_us, std::vector<CommandLong>& to_send, std::vector<CommandResult>& done) {
  while (!queue_.empty()) {
    Pending& p = queue_.front();
    if (p.attempts == 0) {  // start the next command
      p.attempts = 1;
      p.first_sent_us = p.last_sent_us = now_us;
      p.cmd.confirmation = 0;
      to_send.push_back(p.cmd);
      break;
    }
    const TimeUs wait = p.in_progress ? params_.in_progress_timeout_us : params_.retry_period_us;
    if (now_us - p.last_sent_us < wait) break;
    if (p.in_progress || p.attempts >= params_.max_attempts) {
      complete(p, CommandOutcome::timeout, 255, now_us);
      queue_.pop_front();
      continue;  // the next command may start now
    }
    ++p.attempts;
    p.last_sent_us = now_us;
    p.cmd.confirmation = static_cast<std::uint8_t>(p.attempts - 1);
    to_send.push_back(p.cmd);
    break;
  }
  done.insert(done.end(), done_.begin(), done_.end());
  done_.clear();
}

void CommandQueue::fail_all(CommandOutcome why, TimeUs now_us) {
  for (const Pending& p : queue_) complete(p, why, 255, now_us);
  queue_.clear();
}

bool CommandQueue::has_pending(std::uint16_t command) const {
  for (const Pending& p : queue_) {
    if (p.cmd.command == command) return true;
  }
  return false;
}

TimeUs CommandQueue::next_deadline_us() const {
  if (!done_.empty()) return std::numeric_limits<TimeUs>::min();
  if (queue_.empty()) return std::numeric_limits<TimeUs>::max();
  const Pending& p = queue_.front();
  if (p.attempts == 0) return std::numeric_limits<TimeUs>::min();
  return p.last_sent_us + (p.in_progress ? params_.in_progress_timeout_us : params_.retry_period_us);
}

void CommandQueue::reset() {
  queue_.clear();
  done_.clear();
}

}  // namespace g2u::mavlink
