// Finger gestures from the HandPose: grip (gripper close/open) and flicks (altitude step up/down).
//
// Two independent detectors, each on a configurable set of fingers (docs/gestures.md):
// - Grip: all grip fingers closed (closure >= grip_close_closure) for grip_close_min_ms -> one
//   gripper_close; then all open (closure <= grip_open_closure) for grip_open_min_ms -> one
//   gripper_open. The gripper follows a held fist.
// - Flick: the flick fingers, open and at rest for flick_rest_min_ms, close (closure >=
//   flick_close_closure) and reopen (<= flick_open_closure) within flick_min_ms..flick_max_ms.
//   One flick -> altitude_up, reported once double_window_ms has passed with no second flick;
//   two flicks (the second starting within double_window_ms of the first ending) -> one
//   altitude_down. A closure longer than flick_max_ms is a grip or a hold, never a flick, and a
//   flick is shorter than grip_close_min_ms, so the two gestures cannot be confused.
// Every level change is debounced (debounce_ms), so spikes and tremor do not count. While Finger
// Lock is engaged, or a needed finger is absent, nothing is recognised and the detectors start over.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "g2u/types.hpp"

namespace g2u {

/// Bit of finger slot i (thumb = 0 ... little = 4) in a finger mask.
inline constexpr unsigned finger_bit(ImuId id) { return 1u << (index_of(id) - 1); }

struct GesturesParams {
  /// Fingers whose fist drives the gripper. Default index and middle.
  unsigned grip_fingers = finger_bit(ImuId::index) | finger_bit(ImuId::middle);
  /// Fingers that flick for altitude steps. Default index and middle.
  unsigned flick_fingers = finger_bit(ImuId::index) | finger_bit(ImuId::middle);
  /// Grip closed when every grip finger's closure is at or above this, 0..1. Default 0.7.
  double grip_close_closure = 0.7;
  /// Grip open when every grip finger's closure is at or below this, 0..1. Default 0.35.
  double grip_open_closure = 0.35;
  /// Closed this long -> gripper_close, ms. Default 600 ms.
  double grip_close_min_ms = 600.0;
  /// Open this long after a gripper_close -> gripper_open, ms. Default 300 ms.
  double grip_open_min_ms = 300.0;
  /// Flick closed at or above this closure (every flick finger), 0..1. Default 0.6.
  double flick_close_closure = 0.6;
  /// Flick open at or below this closure (every flick finger), 0..1. Default 0.3.
  double flick_open_closure = 0.3;
  /// Shortest flick (leaving open to being open again), ms. Default 80 ms.
  double flick_min_ms = 80.0;
  /// Longest flick, ms (must stay below grip_close_min_ms). Default 400 ms.
  double flick_max_ms = 400.0;
  /// The fingers must be open this long before a first flick, ms. Default 300 ms.
  double flick_rest_min_ms = 300.0;
  /// A second flick must start within this after the first ends (-> altitude_down); otherwise the
  /// first is reported as altitude_up when it passes, ms. Default 400 ms.
  double double_window_ms = 400.0;
  /// A closure level must persist this long to count (rejects spikes and tremor), ms. Default 30 ms.
  double debounce_ms = 30.0;
};

/// The events of one update (at most a few; usually none).
struct GestureEvents {
  std::array<GestureEvent, 4> items{};
  std::size_t count = 0;

  void push(GestureKind kind, std::uint64_t t_us) {
    if (count < items.size()) items[count++] = GestureEvent{kind, t_us};
  }
  const GestureEvent* begin() const { return items.data(); }
  const GestureEvent* end() const { return items.data() + count; }
  bool empty() const { return count == 0; }
};

/// Closure level of a finger set, debounced.
enum class ClosureLevel : std::uint8_t { unknown, open, between, closed };

struct DebouncedLevel {
  ClosureLevel level = ClosureLevel::unknown;      ///< accepted level
  std::uint64_t since_us = 0;                      ///< glove time the accepted level began
  ClosureLevel candidate = ClosureLevel::unknown;  ///< raw level being confirmed
  std::uint64_t candidate_since_us = 0;
};

struct GesturesState {
  bool have_time = false;
  std::uint64_t last_t_us = 0;
  // Grip detector.
  DebouncedLevel grip;
  bool gripper_closed = false;  ///< the last grip event was gripper_close
  // Flick detector.
  DebouncedLevel flick;
  enum class Flick : std::uint8_t { unarmed, armed, in_flick } flick_phase = Flick::unarmed;
  bool flick_reached_closed = false;  ///< the flick in progress reached the closed level
  std::uint64_t flick_start_us = 0;   ///< when the flick in progress left the open level
  bool pending_first = false;         ///< one flick done, waiting for a second
  std::uint64_t pending_end_us = 0;   ///< when the pending flick ended
  bool second_flick = false;          ///< the flick in progress is the second of a pair
  std::uint64_t rejected = 0;         ///< frames with a non-monotonic time stamp (ignored)
  std::uint64_t suppressed = 0;       ///< frames under Finger Lock
  std::uint64_t absent = 0;           ///< frames with a needed finger absent
};

class Gestures {
 public:
  explicit Gestures(const GesturesParams& params = {});

  /// One step per HandPose (glove time pose.t_us, non-decreasing). Returns the recognised events.
  GestureEvents update(const HandPose& pose);

  const GesturesParams& params() const { return params_; }
  void set_params(const GesturesParams& params) { params_ = params; }
  const GesturesState& state() const { return state_; }
  void set_state(const GesturesState& state) { state_ = state; }
  void reset() { state_ = {}; }

  /// Raw level of a finger set: unknown when a finger of the mask is absent or the mask is empty.
  static ClosureLevel level_of(const HandPose& pose, unsigned mask, double open_closure,
                               double close_closure);
  /// The gesture being recognised right now, for the operator's display: "altitude_step" while a
  /// flick is under way or waiting for a possible second one, "gripper_close" / "gripper_open"
  /// while the fingers hold the other grip level but not yet long enough; nullptr otherwise.
  const char* in_progress() const;

 private:
  void update_grip(const HandPose& pose, GestureEvents& out);
  void update_flick(const HandPose& pose, GestureEvents& out);
  void flick_level_changed(ClosureLevel from, const DebouncedLevel& now, GestureEvents& out);
  void suppress();  ///< Finger Lock: forget levels and pending flicks (the gripper state stays)

  GesturesParams params_;
  GesturesState state_;
};

}  // namespace g2u
