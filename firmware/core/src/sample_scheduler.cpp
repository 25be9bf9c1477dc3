// Fixed-rate sampling scheduler (see sample_scheduler.hpp).
#include "g2u_fw/sample_scheduler.hpp"

#include <cmath>

namespace g2u::fw {

SampleScheduler::SampleScheduler(const Params& p) : params_(p) {
  if (!(params_.rate_hz > 0.0) || params_.rate_hz > 2000.0) params_.rate_hz = 200.0;
}

void SampleScheduler::start(std::uint64_t now_us) {
  state_ = State{};
  state_.started = true;
  state_.start_us = now_us;
}

std::uint64_t SampleScheduler::deadline_us(std::uint64_t k) const {
  const double offset = std::round(static_cast<double>(k) * 1e6 / params_.rate_hz);
  return state_.start_us + static_cast<std::uint64_t>(offset);
}

SampleScheduler::Tick SampleScheduler::poll(std::uint64_t now_us) {
  if (!state_.started) start(now_us);
  Tick t;
  if (now_us < deadline_us(state_.next_k)) return t;
  // Later than max_late periods: skip to the newest due sample instead of bursting the backlog.
  std::uint32_t skipped = 0;
  if (deadline_us(state_.next_k + params_.max_late + 1) <= now_us) {
    while (deadline_us(state_.next_k + 1) <= now_us) {
      ++state_.next_k;
      ++skipped;
    }
  }
  state_.missed += skipped;
  t.due = true;
  t.k = state_.next_k;
  t.deadline_us = deadline_us(state_.next_k);
  t.skipped = skipped;
  ++state_.next_k;
  return t;
}

}  // namespace g2u::fw
