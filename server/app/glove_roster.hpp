// Which glove the console obeys, from which address, and the others it hears (docs/operator-guide.md,
// "Faults"). Pure: a frame's glove id, source address and receive time in, a verdict out.
//
// - The obeyed glove is the configured glove_id, or else the first glove heard.
// - It is pinned to the address of its first accepted frame. While it streams, frames with its id
//   from any other address are not obeyed (counted, the glove_intruder alarm), and such an address
//   is remembered as a rival. Once the pinned glove is stale (SafetyArbiter::glove_fresh), a new
//   address takes the pin (the glove rebooted), but a rival only after the operator's Reset pose or
//   after a long silence with the vehicle disarmed on the ground.
// - Other gloves are listed for the snapshot, at most kMaxListed of them; the rest only counted.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "g2u/safety_arbiter.hpp"
#include "g2u/types.hpp"

namespace g2u::app {

/// A UDP source address as text ("192.168.4.2:50000"): pinning compares these.
using GloveAddress = std::string;

class GloveRoster {
 public:
  static constexpr std::size_t kMaxListed = 16;           ///< other gloves listed in the snapshot
  static constexpr TimeUs kOtherForgetUs = 5'000'000;     ///< another glove unheard this long is dropped
  static constexpr TimeUs kIntruderForgetUs = 5'000'000;  ///< glove_intruder clears after this quiet

  enum class Verdict {
    obey,      ///< the obeyed glove from its pinned address (or just pinned there)
    other,     ///< another glove: listed or counted, not obeyed
    intruder,  ///< the obeyed glove's id from a second address: not obeyed (see intruder_message)
  };

  /// configured_id: the config's glove_id ("" = the first glove heard).
  explicit GloveRoster(std::string configured_id = {}) : configured_id_(std::move(configured_id)) {}

  /// A decoded frame. flying: the vehicle is armed or in the air (a rival is never let in then
  /// without a Reset pose). idle_after_us: session.end_silence_ms, in microseconds.
  Verdict on_frame(const std::string& glove_id, const GloveAddress& from, TimeUs now_us,
                   const SafetyArbiterParams& arbiter, TimeUs idle_after_us, bool flying);
  /// The control tick: forgets other gloves unheard for kOtherForgetUs. Returns true when the
  /// glove_intruder alarm should clear (no intruder frame for kIntruderForgetUs).
  bool on_tick(TimeUs now_us);
  /// The operator's Reset pose: while the pinned glove is stale, the next address is obeyed.
  void on_reset_pose(TimeUs now_us, const SafetyArbiterParams& arbiter);

  /// Whether the obeyed glove's latest frame is fresh at now_us (the one staleness rule).
  bool fresh(TimeUs now_us, const SafetyArbiterParams& arbiter) const;
  /// The latest obeyed frame's receive time; none before the first one.
  std::optional<TimeUs> last_frame_us() const { return last_frame_us_; }
  const std::string& obeyed_id() const { return obeyed_; }
  const std::optional<GloveAddress>& pinned() const { return pinned_; }
  /// The alarm text for the latest intruder verdict.
  const std::string& intruder_message() const { return intruder_message_; }
  std::uint64_t intruder_frames() const { return intruder_frames_; }
  /// Other gloves heard lately, by id (value: last heard), and how many frames came from
  /// unlisted ones.
  const std::map<std::string, TimeUs>& others() const { return others_; }
  std::uint64_t others_unlisted_frames() const { return others_unlisted_; }
  /// When a new address took the pin: "now obeyed at B (was A, silent N ms)", once; else "".
  std::string take_repin_note();

 private:
  bool source_ok(const GloveAddress& from, TimeUs now_us, const SafetyArbiterParams& arbiter,
                 TimeUs idle_after_us, bool flying);

  std::string configured_id_;
  std::string obeyed_;
  std::optional<GloveAddress> pinned_;
  std::optional<GloveAddress> rival_;  ///< heard with the obeyed id while the pinned glove streamed
  std::optional<TimeUs> last_frame_us_;
  bool repin_requested_ = false;
  std::uint64_t intruder_frames_ = 0;
  std::optional<TimeUs> intruder_last_us_;
  std::string intruder_message_;
  std::string repin_note_;
  std::map<std::string, TimeUs> others_;
  std::uint64_t others_unlisted_ = 0;
};

}  // namespace g2u::app
