// Which glove datagrams are authentic (docs/protocol.md, "Authenticated frames"). Without a pairing
// every datagram passes (frames are not authenticated, the dashboard says so). With one, a datagram
// must carry a valid tag before it is decoded, and then a (boot, seq) newer than the anti-replay
// window allows. Pure: datagrams, frames and times in, verdicts out.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "app/glove_pairing.hpp"
#include "g2u/glove_auth.hpp"
#include "g2u/types.hpp"

namespace g2u::app {

class GloveGate {
 public:
  static constexpr TimeUs kAlarmForgetUs = 5'000'000;  ///< glove_auth clears after this quiet

  GloveGate() = default;
  explicit GloveGate(const GlovePairing& pairing);

  /// A pairing is configured: unauthenticated frames are refused.
  bool required() const { return auth_ != nullptr; }
  /// The paired glove's id ("" without a pairing).
  const std::string& paired_id() const { return paired_id_; }

  /// Before decoding: none, unauthenticated or bad_mac. A refusal is counted, from `from`.
  RejectReason check_tag(std::string_view datagram, const std::string& from, TimeUs now_us);
  /// After decoding: none, unauthenticated (no boot) or replayed. A refusal is counted, from `from`.
  RejectReason check_order(const GloveFrame& frame, const std::string& from, TimeUs now_us);
  /// True once after an accepted frame began a new boot (the caller saves mark()).
  bool take_new_boot() { return window_.take_new_boot(); }
  /// The newest accepted (boot, seq), to resume from after a restart.
  std::optional<ReplayMark> mark() const { return window_.newest(); }

  /// Frames refused so far.
  std::uint64_t refused() const { return refused_; }
  /// The glove_auth alarm's text: the kinds refused since the alarm began and the first sender.
  /// It changes at most three times per alarm (once per kind), so a flood of refusals does not
  /// become a flood of alarm events.
  std::string alarm_message() const;
  /// The control tick: true when the glove_auth alarm should clear (no refusal for kAlarmForgetUs).
  bool on_tick(TimeUs now_us);

 private:
  RejectReason refuse(RejectReason r, const std::string& from, TimeUs now_us);

  std::unique_ptr<GloveAuthenticator> auth_;
  std::string paired_id_;
  ReplayWindow window_;
  std::uint64_t refused_ = 0;
  std::optional<TimeUs> last_refused_us_;
  unsigned kinds_ = 0;      ///< since the alarm began: 1 unauthenticated, 2 bad_mac, 4 replayed
  std::string first_from_;  ///< since the alarm began
};

}  // namespace g2u::app
