// The obeyed glove, its pinned address and the other gloves heard (glove_roster.hpp).
#include "app/glove_roster.hpp"

#include <utility>

namespace g2u::app {

GloveRoster::Verdict GloveRoster::on_frame(const std::string& glove_id, const GloveAddress& from,
                                           TimeUs now_us, const SafetyArbiterParams& arbiter,
                                           TimeUs idle_after_us, bool flying) {
  if (obeyed_.empty()) obeyed_ = configured_id_.empty() ? glove_id : configured_id_;
  if (glove_id != obeyed_) {
    // Remember a bounded number of other gloves: a flood of made-up ids must not grow memory.
    if (others_.size() < kMaxListed || others_.count(glove_id) != 0) {
      others_[glove_id] = now_us;
    } else {
      ++others_unlisted_;
    }
    return Verdict::other;
  }
  if (!source_ok(from, now_us, arbiter, idle_after_us, flying)) return Verdict::intruder;
  last_frame_us_ = now_us;
  return Verdict::obey;
}

bool GloveRoster::source_ok(const GloveAddress& from, TimeUs now_us, const SafetyArbiterParams& arbiter,
                            TimeUs idle_after_us, bool flying) {
  if (pinned_ && *pinned_ != from) {
    const bool pinned_fresh = fresh(now_us, arbiter);
    if (pinned_fresh) rival_ = from;
    const bool rival = rival_ && *rival_ == from;
    const bool idle = now_us - *last_frame_us_ > idle_after_us && !flying;
    if (pinned_fresh || (rival && !repin_requested_ && !idle)) {
      ++intruder_frames_;
      intruder_last_us_ = now_us;
      intruder_message_ = "glove " + obeyed_ + " also streams from " + from +
                          ": ignored (the console obeys " + *pinned_ +
                          "; Reset pose while that one is silent moves it)";
      return false;
    }
    repin_note_ = "glove " + obeyed_ + " now obeyed at " + from + " (was " + *pinned_ + ", silent " +
                  std::to_string((now_us - *last_frame_us_) / 1000) + " ms)";
    rival_.reset();
  }
  pinned_ = from;
  repin_requested_ = false;
  return true;
}

bool GloveRoster::on_tick(TimeUs now_us) {
  for (auto it = others_.begin(); it != others_.end();) {
    it = now_us - it->second > kOtherForgetUs ? others_.erase(it) : std::next(it);
  }
  if (intruder_last_us_ && now_us - *intruder_last_us_ > kIntruderForgetUs) {
    intruder_last_us_.reset();
    return true;
  }
  return false;
}

void GloveRoster::on_reset_pose(TimeUs now_us, const SafetyArbiterParams& arbiter) {
  if (!fresh(now_us, arbiter)) repin_requested_ = true;  // a glove back from another address may be obeyed
}

bool GloveRoster::fresh(TimeUs now_us, const SafetyArbiterParams& arbiter) const {
  return last_frame_us_ && SafetyArbiter::glove_fresh(*last_frame_us_, now_us, arbiter);
}

std::string GloveRoster::take_repin_note() { return std::exchange(repin_note_, {}); }

}  // namespace g2u::app
