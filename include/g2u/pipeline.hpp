// The glove pipeline composed: decoded frame -> sequence -> median -> calibration -> wrist and
// finger estimates -> reference pose -> gestures -> control mapping -> safety arbiter, and
// telemetry -> haptic policy. Pure and deterministic: time comes from the glove's t_us and the
// now_us passed in, so replaying the recorded inputs reproduces every output bit for bit.
#pragma once

#include <array>
#include <cstdint>

#include "g2u/calibration.hpp"
#include "g2u/control_mapping.hpp"
#include "g2u/finger_filter.hpp"
#include "g2u/gestures.hpp"
#include "g2u/haptic_policy.hpp"
#include "g2u/reference_pose.hpp"
#include "g2u/safety_arbiter.hpp"
#include "g2u/sequence_tracker.hpp"
#include "g2u/types.hpp"
#include "g2u/wrist_estimator.hpp"
#include "g2u_fw/median_filter.hpp"

namespace g2u {

struct PipelineParams {
  /// Half-width n of the median filter applied to every channel (window 2n+1, n samples of
  /// delay), for gloves that do not filter on board. 0 = off. Default 0 (our firmware filters).
  int median_half_width = 0;
  SequenceTrackerParams sequence;
  GloveCalibration calibration;
  WristEstimatorParams wrist;
  /// Re-acquisition of the wrist estimate after a gap or a persistent disagreement with the
  /// accelerometer (docs/estimators.md): re-initialise, and no motion until it agrees again.
  ReacquisitionParams reacquisition;
  FingerFilterParams fingers;
  ReferencePoseParams reference;
  GesturesParams gestures;
  ControlMappingParams mapping;
  SafetyArbiterParams arbiter;
  HapticPolicyParams haptics;
};

/// An operator request that changes pipeline state; recorded and replayed like any input.
enum class OperatorOp : std::uint8_t {
  reset_pose,  ///< the next frame becomes the neutral pose
  hold,        ///< zero velocity until the hand returns to neutral
  takeoff,     ///< the altitude target becomes alt_m
};
struct OperatorInput {
  OperatorOp op = OperatorOp::reset_pose;
  double alt_m = 0.0;  ///< takeoff altitude, m
};

/// Frame rate and loss of the obeyed glove's stream.
struct SequenceStats {
  double rate_hz = 0.0;
  double loss_fraction = 0.0;
  SequenceCounters counters;
};

class Pipeline {
 public:
  struct FrameOutput {
    bool used = false;  ///< false: dropped (duplicate or late), nothing else below is set
    SeqVerdict seq;
    GloveFrame filtered;  ///< after the median filter, before calibration (the wizard's input)
    GloveFrame calibrated;
    HandPose pose;
    GestureEvents gestures;
    FlightIntent intent;       ///< zero velocities while hold_latched or reacquiring
    bool reacquiring = false;  ///< the wrist estimate was re-acquired and is not trusted yet
  };
  struct Decision {
    FlightCommand command;  ///< motion_enabled false (hover) while reacquiring
    SafetyAlarms alarms;
    bool hold_latched = false;
    /// The wrist estimate is being re-acquired (after a gap in the glove stream or a persistent
    /// disagreement with the accelerometer): hovering, Finger Lock held, usually for < 100 ms.
    bool reacquiring = false;
  };

  explicit Pipeline(const PipelineParams& params = {});

  /// One decoded frame of the obeyed glove, received at console time now_us.
  FrameOutput on_frame(const GloveFrame& frame, TimeUs now_us);
  /// The command to send now (after every frame and on the 50 Hz control tick).
  Decision decide(const Telemetry& telemetry, TimeUs now_us);
  /// The haptic cue for this telemetry (on every telemetry message).
  g2u::HapticDecision haptics(const Telemetry& telemetry, TimeUs now_us);
  void apply(const OperatorInput& in, TimeUs now_us);

  /// New parameters; estimator and filter state is kept (a changed wrist filter kind restarts
  /// the wrist estimate), calibration and the neutral pose take effect at once.
  void set_params(const PipelineParams& params);
  const PipelineParams& params() const { return params_; }

  const HandPose& pose() const { return pose_; }
  /// Fingers this glove has reported at all (the dashboard shows only those).
  std::array<bool, kFingerCount> finger_layout() const { return finger_layout_; }
  bool gripper_closed() const { return gestures_.state().gripper_closed; }
  /// The gesture being recognised (Gestures::in_progress), or nullptr.
  const char* gesture_in_progress() const { return pose_.finger_lock ? nullptr : gestures_.in_progress(); }
  bool hold_latched() const { return hold_latched_; }
  /// The wrist estimate is being re-acquired: no motion until it agrees with the accelerometer.
  bool reacquiring() const { return reacquisition_.reacquiring(); }
  const Reacquisition& reacquisition() const { return reacquisition_; }
  SequenceStats sequence_stats() const;
  const WristEstimator& wrist() const { return wrist_; }

  /// Everything the pipeline remembers between inputs (not its parameters): saved when a session
  /// starts mid-flight and restored by its replay, as VQF saves its State. Trivially copyable.
  struct State;
  State state() const;
  void set_state(const State& s);

 private:
  void filter_median(GloveFrame& frame);
  void apply_calibration_params();

  PipelineParams params_;
  SequenceTracker sequence_;
  std::array<fw::ImuMedianFilter<7>, kImuCount> median_{};
  WristEstimator wrist_;
  Reacquisition reacquisition_;
  FingerFilter fingers_;
  ReferencePose reference_;
  Gestures gestures_;
  ControlMapping mapping_;
  SafetyArbiter arbiter_;
  HapticPolicy haptic_;

  HandPose pose_;
  SafetyInput safety_in_;
  std::array<bool, kFingerCount> finger_layout_{};
  bool reset_requested_ = false;
  bool hold_latched_ = false;
};

struct Pipeline::State {
  SequenceTrackerState sequence;
  std::array<fw::ImuMedianFilter<7>, kImuCount> median{};
  WristEstimatorState wrist;
  ReacquisitionState reacquisition;
  FingerFilterState fingers;
  ReferencePoseState reference;
  GesturesState gestures;
  ControlMappingState mapping;
  SafetyArbiterState arbiter;
  HapticPolicyState haptic;
  HandPose pose;
  SafetyInput safety_in;
  std::array<bool, kFingerCount> finger_layout{};
  bool reset_requested = false;
  bool hold_latched = false;
};

}  // namespace g2u
