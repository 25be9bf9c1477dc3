// Sequence tracking: serial-number arithmetic on the 32-bit seq, a 64-frame receive mask, t_us checks.
#include "g2u/sequence_tracker.hpp"

#include <algorithm>

namespace g2u {

const char* to_string(SeqClass c) {
  switch (c) {
    case SeqClass::first:
      return "first";
    case SeqClass::in_order:
      return "in_order";
    case SeqClass::gap:
      return "gap";
    case SeqClass::duplicate:
      return "duplicate";
    case SeqClass::reordered:
      return "reordered";
    case SeqClass::clock_jump:
      return "clock_jump";
    case SeqClass::restart:
      return "restart";
    case SeqClass::count:
      break;
  }
  return "unknown";
}

SequenceTracker::SequenceTracker(const SequenceTrackerParams& params) { set_params(params); }

void SequenceTracker::set_params(const SequenceTrackerParams& params) {
  params_ = params;
  params_.max_gap_frames = std::clamp<std::uint32_t>(params.max_gap_frames, 1u, 0x7FFFFFFFu);
  params_.reorder_window_frames = std::clamp<std::uint32_t>(params.reorder_window_frames, 1u, 63u);
  params_.restart_confirm_frames = std::max<std::uint32_t>(params.restart_confirm_frames, 1u);
  params_.rate_window_frames =
      std::clamp<std::uint32_t>(params.rate_window_frames, 2u, static_cast<std::uint32_t>(kMaxRateWindow));
  state_.window_count = 0;  // ring indices depend on the window length
}

SeqVerdict SequenceTracker::update(std::uint32_t seq, std::uint64_t t_us) {
  if (!state_.started) return count(anchor(SeqClass::first, seq, t_us));
  // Serial-number arithmetic (RFC 1982): the step from the newest, modulo 2^32.
  const std::uint32_t d = seq - state_.newest_seq;
  if (d == 0) return count({SeqClass::duplicate, false, false, 0, 0});
  if (d < 0x80000000u) {
    if (d > params_.max_gap_frames) return count(anchor(SeqClass::restart, seq, t_us));
    return count(accept_forward(d, seq, t_us));
  }
  return count(handle_behind(0u - d, seq, t_us));
}

SeqVerdict SequenceTracker::accept_forward(std::uint32_t d, std::uint32_t seq, std::uint64_t t_us) {
  SeqVerdict v;
  v.accept = true;
  v.lost = d - 1;
  const bool backwards = t_us < state_.newest_t_us;
  const std::uint64_t step_us = backwards ? 0 : t_us - state_.newest_t_us;
  // Per seq step, so a gap of k frames may legitimately span k times the limit.
  const bool jump = backwards || step_us / d > params_.clock_jump_limit_us;
  state_.candidate_count = 0;
  state_.received_mask = d >= 64 ? 1u : (state_.received_mask << d) | 1u;
  state_.newest_seq = seq;
  state_.newest_t_us = t_us;
  if (jump) {
    v.cls = SeqClass::clock_jump;
    v.time_restart = true;
    state_.window_count = 0;  // the time base changed: rates across it mean nothing
    window_push(t_us, 0);
    return v;
  }
  v.cls = d == 1 ? SeqClass::in_order : SeqClass::gap;
  v.dt_us = step_us;
  window_push(t_us, v.lost);
  return v;
}

SeqVerdict SequenceTracker::handle_behind(std::uint32_t back, std::uint32_t seq, std::uint64_t t_us) {
  const bool far_in_seq = back > params_.reorder_window_frames;
  const bool far_in_time = t_us + params_.clock_jump_limit_us < state_.newest_t_us;
  if (!far_in_seq && !far_in_time) {
    const std::uint64_t bit = std::uint64_t{1} << back;  // back <= 63
    if ((state_.received_mask & bit) != 0) return {SeqClass::duplicate, false, false, 0, 0};
    state_.received_mask |= bit;
    ++state_.counters.late_recovered;
    return {SeqClass::reordered, false, false, 0, 0};
  }
  // Far behind: either a stray old datagram or a restarted glove. Only a run of consecutive frames
  // re-anchors, so one stray datagram cannot reset the stream.
  const bool continues =
      state_.candidate_count > 0 && seq == state_.candidate_seq + 1u && t_us >= state_.candidate_t_us;
  state_.candidate_count = continues ? state_.candidate_count + 1 : 1;
  state_.candidate_seq = seq;
  state_.candidate_t_us = t_us;
  if (state_.candidate_count >= params_.restart_confirm_frames) return anchor(SeqClass::restart, seq, t_us);
  return {SeqClass::reordered, false, false, 0, 0};
}

SeqVerdict SequenceTracker::anchor(SeqClass cls, std::uint32_t seq, std::uint64_t t_us) {
  state_.started = true;
  state_.newest_seq = seq;
  state_.newest_t_us = t_us;
  state_.received_mask = 1;
  state_.candidate_count = 0;
  state_.window_count = 0;
  window_push(t_us, 0);
  return {cls, true, true, 0, 0};
}

void SequenceTracker::window_push(std::uint64_t t_us, std::uint32_t lost) {
  const std::uint32_t n = params_.rate_window_frames;
  if (state_.window_count == 0) state_.window_head = 0;
  state_.window_t_us[state_.window_head] = t_us;
  state_.window_lost[state_.window_head] = lost;
  state_.window_head = (state_.window_head + 1) % n;
  state_.window_count = std::min(state_.window_count + 1, n);
}

SeqVerdict SequenceTracker::count(SeqVerdict v) {
  ++state_.counters.by_class[static_cast<std::size_t>(v.cls)];
  state_.counters.lost_frames += v.lost;
  return v;
}

double SequenceTracker::frame_rate_hz() const {
  const std::uint32_t c = state_.window_count;
  if (c < 2) return 0.0;
  const std::uint32_t n = params_.rate_window_frames;
  const std::uint32_t newest = (state_.window_head + n - 1) % n;
  const std::uint32_t oldest = (state_.window_head + n - c) % n;
  const std::uint64_t span_us = state_.window_t_us[newest] - state_.window_t_us[oldest];
  if (span_us == 0) return 0.0;
  // Frames sent over the span: the received ones plus those lost between them.
  double sent = static_cast<double>(c - 1);
  for (std::uint32_t k = 1; k < c; ++k) sent += state_.window_lost[(oldest + k) % n];
  return sent * 1e6 / static_cast<double>(span_us);
}

double SequenceTracker::loss_fraction() const {
  const std::uint32_t c = state_.window_count;
  if (c < 2) return 0.0;
  const std::uint32_t n = params_.rate_window_frames;
  const std::uint32_t oldest = (state_.window_head + n - c) % n;
  double lost = 0.0;
  for (std::uint32_t k = 1; k < c; ++k) lost += state_.window_lost[(oldest + k) % n];
  return lost / (lost + static_cast<double>(c - 1));
}

}  // namespace g2u
