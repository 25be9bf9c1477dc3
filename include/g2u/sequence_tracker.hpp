// Classifies glove frames by seq (uint32, wraps) and t_us: in order, gap, duplicate, late, clock jump,
// restart.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace g2u {

/// What a frame is relative to the stream so far (docs/protocol.md, "Sequence classification").
enum class SeqClass : std::uint8_t {
  first,       ///< the first frame since reset: accepted, no dt
  in_order,    ///< seq = newest + 1, t_us plausible: accepted
  gap,         ///< seq = newest + k, 1 < k <= max_gap_frames: accepted, k - 1 frames lost
  duplicate,   ///< a seq already received (the newest or one of the window behind it): drop
  reordered,   ///< older than the newest and not received before (arrived late): drop
  clock_jump,  ///< seq moves forward but t_us goes backwards or jumps by more than
               ///< clock_jump_limit_us per seq step: accepted, but time restarts (no dt)
  restart,     ///< the stream restarted (glove reboot, seq jump beyond the limits, confirmed):
               ///< accepted, the tracker re-anchors, time restarts (no dt)
  count
};
inline constexpr std::size_t kSeqClassCount = static_cast<std::size_t>(SeqClass::count);

/// Stable snake_case name ("in_order", "gap", ...).
const char* to_string(SeqClass c);

struct SequenceTrackerParams {
  /// A forward seq step up to this many frames is a gap; beyond it, a restart. Default 10000
  /// (100 s at 100 Hz).
  std::uint32_t max_gap_frames = 10000;
  /// How far behind the newest a frame may be and still count as late (reordered/duplicate);
  /// further behind, it is a restart candidate. Frames; 1..63. Default 63.
  std::uint32_t reorder_window_frames = 63;
  /// Largest plausible t_us advance per seq step; more, or t_us going backwards, while seq moves
  /// forward is a clock jump. Also: a frame behind the newest whose t_us is more than this behind
  /// is a restart candidate rather than a late frame. Microseconds. Default 1 s.
  std::uint64_t clock_jump_limit_us = 1'000'000;
  /// Consecutive restart candidates (seq +1 each, t_us not backwards) needed to re-anchor on a
  /// stream that went backwards (glove reboot). Candidates before that are dropped. Default 3.
  std::uint32_t restart_confirm_frames = 3;
  /// Frames over which rate and loss are estimated; 2..kMaxRateWindow. Default 100.
  std::uint32_t rate_window_frames = 100;
};

inline constexpr std::size_t kMaxRateWindow = 256;

/// Per-class counters and loss totals since reset.
struct SequenceCounters {
  std::array<std::uint64_t, kSeqClassCount> by_class{};
  std::uint64_t lost_frames = 0;     ///< sum of the gaps (frames that never arrived in order)
  std::uint64_t late_recovered = 0;  ///< of those, frames that arrived later (reordered)
  std::uint64_t count(SeqClass c) const { return by_class[static_cast<std::size_t>(c)]; }
};

/// Everything that evolves (get/set/reset for save, restore and replay).
struct SequenceTrackerState {
  bool started = false;
  std::uint32_t newest_seq = 0;     ///< highest accepted seq (serial-number order)
  std::uint64_t newest_t_us = 0;    ///< t_us of that frame
  std::uint64_t received_mask = 0;  ///< bit i: seq newest_seq - i was received (bit 0 = newest)
  // Restart candidate (a run of frames far behind the newest).
  std::uint32_t candidate_count = 0;
  std::uint32_t candidate_seq = 0;
  std::uint64_t candidate_t_us = 0;
  // Rate window: t_us and lost-before count of the last accepted frames since the last time
  // discontinuity (ring buffer).
  std::array<std::uint64_t, kMaxRateWindow> window_t_us{};
  std::array<std::uint32_t, kMaxRateWindow> window_lost{};
  std::uint32_t window_head = 0;   ///< next slot to write
  std::uint32_t window_count = 0;  ///< filled slots
  SequenceCounters counters;
};

/// The verdict on one frame.
struct SeqVerdict {
  SeqClass cls = SeqClass::first;
  bool accept = false;        ///< true: pass the frame on; false: drop it (late or duplicate)
  bool time_restart = false;  ///< accepted but do not integrate across it (first, clock_jump, restart)
  std::uint32_t lost = 0;     ///< frames missing just before this one (gap size - 1)
  std::uint64_t dt_us = 0;    ///< t_us since the previous accepted frame; 0 when time_restart or dropped
};

/// Sequence tracking stage. Pure: driven by the frame's seq and t_us only.
class SequenceTracker {
 public:
  explicit SequenceTracker(const SequenceTrackerParams& params = {});

  /// Classifies one decoded frame. Call once per frame, in arrival order.
  SeqVerdict update(std::uint32_t seq, std::uint64_t t_us);

  /// The glove's send rate over the window, Hz, from glove timestamps (frames received plus frames
  /// lost between them, over the time they span); 0 with fewer than 2 frames in the window.
  double frame_rate_hz() const;
  /// Fraction of frames not delivered in order over the window: lost / (received + lost), 0..1.
  double loss_fraction() const;

  const SequenceCounters& counters() const { return state_.counters; }
  const SequenceTrackerParams& params() const { return params_; }
  void set_params(const SequenceTrackerParams& params);  ///< clamps to valid ranges; clears the rate window
  const SequenceTrackerState& state() const { return state_; }
  void set_state(const SequenceTrackerState& state) { state_ = state; }
  void reset() { state_ = SequenceTrackerState{}; }

 private:
  SeqVerdict accept_forward(std::uint32_t d, std::uint32_t seq, std::uint64_t t_us);
  SeqVerdict handle_behind(std::uint32_t back, std::uint32_t seq, std::uint64_t t_us);
  SeqVerdict anchor(SeqClass cls, std::uint32_t seq, std::uint64_t t_us);
  void window_push(std::uint64_t t_us, std::uint32_t lost);
  SeqVerdict count(SeqVerdict v);

  SequenceTrackerParams params_;
  SequenceTrackerState state_;
};

}  // namespace g2u
