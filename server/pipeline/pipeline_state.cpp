// Pipeline::State: the whole pipeline's memory, saved and restored (a session that starts
// mid-flight records it; its replay starts from it).
#include <type_traits>

#include "g2u/pipeline.hpp"

namespace g2u {

static_assert(std::is_trivially_copyable_v<Pipeline::State>,
              "Pipeline::State is saved as bytes: every member must be trivially copyable");

Pipeline::State Pipeline::state() const {
  State s;
  s.sequence = sequence_.state();
  s.median = median_;
  s.wrist = wrist_.state();
  s.reacquisition = reacquisition_.state();
  s.fingers = fingers_.state();
  s.reference = reference_.state();
  s.gestures = gestures_.state();
  s.mapping = mapping_.state();
  s.arbiter = arbiter_.state();
  s.haptic = haptic_.state();
  s.pose = pose_;
  s.safety_in = safety_in_;
  s.finger_layout = finger_layout_;
  s.reset_requested = reset_requested_;
  s.hold_latched = hold_latched_;
  return s;
}

void Pipeline::set_state(const State& s) {
  sequence_.set_state(s.sequence);
  median_ = s.median;
  wrist_.set_state(s.wrist);
  reacquisition_.set_state(s.reacquisition);
  fingers_.set_state(s.fingers);
  reference_.set_state(s.reference);
  gestures_.set_state(s.gestures);
  mapping_.set_state(s.mapping);
  arbiter_.set_state(s.arbiter);
  haptic_.set_state(s.haptic);
  pose_ = s.pose;
  safety_in_ = s.safety_in;
  finger_layout_ = s.finger_layout;
  reset_requested_ = s.reset_requested;
  hold_latched_ = s.hold_latched;
}

}  // namespace g2u
