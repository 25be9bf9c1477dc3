// The glove pipeline composed from its stages (include/g2u/pipeline.hpp).
#include "g2u/pipeline.hpp"

#include <cmath>

namespace g2u {

Pipeline::Pipeline(const PipelineParams& params)
    : params_(params),
      sequence_(params.sequence),
      wrist_(params.wrist),
      reacquisition_(params.reacquisition),
      fingers_(params.fingers),
      reference_(params.reference),
      gestures_(params.gestures),
      mapping_(params.mapping),
      arbiter_(params.arbiter),
      haptic_(params.haptics) {
  for (auto& m : median_) m.set_half_width(params.median_half_width);
  apply_calibration_params();
}

void Pipeline::set_params(const PipelineParams& params) {
  const bool wrist_changed =
      params.wrist.kind != params_.wrist.kind || params.wrist.use_mag != params_.wrist.use_mag;
  const bool median_changed = params.median_half_width != params_.median_half_width;
  params_ = params;
  sequence_.set_params(params.sequence);
  if (wrist_changed) wrist_ = WristEstimator(params.wrist);
  reacquisition_.set_params(params.reacquisition);
  if (median_changed) {
    for (auto& m : median_) m.set_half_width(params.median_half_width);
  }
  reference_.set_params(params.reference);
  gestures_.set_params(params.gestures);
  mapping_.set_params(params.mapping);
  arbiter_.set_params(params.arbiter);
  haptic_.set_params(params.haptics);
  apply_calibration_params();
}

void Pipeline::apply_calibration_params() {
  FingerFilterParams fp = params_.fingers;
  for (int i = 0; i < kFingerCount; ++i) {
    const FingerRange& r = params_.calibration.fingers[static_cast<std::size_t>(i)];
    if (!r.calibrated) continue;
    fp.open_deg[static_cast<std::size_t>(i)] = r.flex_open_deg;
    fp.closed_deg[static_cast<std::size_t>(i)] = r.flex_closed_deg;
  }
  fingers_.set_params(fp);
  if (params_.calibration.neutral.present && !reference_.state().reference_set) {
    reference_.set_reference(params_.calibration.neutral.wrist_q);
  }
}

void Pipeline::filter_median(GloveFrame& frame) {
  if (params_.median_half_width <= 0) return;
  for (int i = 0; i < kImuCount; ++i) {
    if (!frame.has(static_cast<ImuId>(i))) continue;
    ImuSample& s = frame.imu[static_cast<std::size_t>(i)];
    double acc[3] = {s.acc_g.x, s.acc_g.y, s.acc_g.z};
    double gyr[3] = {s.gyr_deg_s.x, s.gyr_deg_s.y, s.gyr_deg_s.z};
    double mag[3] = {s.mag_uT.x, s.mag_uT.y, s.mag_uT.z};
    median_[static_cast<std::size_t>(i)].update(acc, gyr, s.has_mag ? mag : nullptr);
    s.acc_g = {acc[0], acc[1], acc[2]};
    s.gyr_deg_s = {gyr[0], gyr[1], gyr[2]};
    if (s.has_mag) s.mag_uT = {mag[0], mag[1], mag[2]};
  }
}

Pipeline::FrameOutput Pipeline::on_frame(const GloveFrame& frame, TimeUs now_us) {
  FrameOutput out;
  out.seq = sequence_.update(frame.seq, frame.t_us);
  if (!out.seq.accept) return out;
  out.used = true;
  out.filtered = frame;
  filter_median(out.filtered);
  out.calibrated = g2u::apply(params_.calibration, out.filtered);
  for (int i = 0; i < kFingerCount; ++i) {
    if (frame.has(static_cast<ImuId>(i + 1))) finger_layout_[static_cast<std::size_t>(i)] = true;
  }

  const ImuSample& wrist = out.calibrated.imu[static_cast<std::size_t>(index_of(ImuId::wrist))];
  const double dt_s = static_cast<double>(out.seq.dt_us) * 1e-6;
  ReferencePoseInput ref;
  ref.t_us = frame.t_us;
  // After a gap the estimate is stale: re-initialise from this frame instead of integrating across
  // the gap (the glove rate only raises the limit; it is read only then, its window is a loop).
  const bool maybe_gap =
      out.seq.time_restart || static_cast<double>(out.seq.dt_us) > params_.reacquisition.max_gap_ms * 1000.0;
  const bool gap = maybe_gap && reacquisition_.is_gap(out.seq.cls == SeqClass::first, out.seq.time_restart,
                                                      out.seq.dt_us, sequence_.frame_rate_hz());
  if (gap) {
    ref.wrist_q = wrist_.reacquire(wrist);
    fingers_.restart();
  } else {
    ref.wrist_q = wrist_.update(wrist, dt_s);
  }
  ref.heading_step_rad = wrist_.heading_step_rad();
  const ReacquisitionStep reacq =
      reacquisition_.update(frame.t_us, wrist, ref.wrist_q, wrist_.bias_deg_s(), gap);
  if (reacq.reinitialise) {  // the accelerometer disagrees: re-initialise from its block mean
    ImuSample measured = wrist;
    measured.acc_g = reacq.up;
    ref.wrist_q = wrist_.reacquire(measured);
    ref.heading_step_rad += wrist_.heading_step_rad();
  }
  out.reacquiring = reacq.reacquiring;
  ref.reacquiring = reacq.reacquiring;
  ref.wrist_rate_deg_s = wrist.gyr_deg_s;
  ref.wrist_bias_deg_s = wrist_.bias_deg_s();
  ref.fingers = fingers_.update(out.calibrated);
  ref.btn = frame.btn;
  ref.reset_requested = reset_requested_;
  ref.motion_requested = safety_in_.has_intent && safety_in_.intent.motion_requested;
  reset_requested_ = false;
  out.pose = reference_.update(ref);
  out.gestures = gestures_.update(out.pose);
  out.intent = mapping_.update(out.pose, out.gestures);

  // Hold latches zero motion until the hand has come back to neutral.
  if (hold_latched_ && !out.intent.motion_requested) hold_latched_ = false;
  if (hold_latched_ || out.reacquiring) {
    out.intent.forward_m_s = 0.0;
    out.intent.right_m_s = 0.0;
    out.intent.yaw_rate_deg_s = 0.0;
  }
  pose_ = out.pose;
  safety_in_.has_intent = true;
  safety_in_.intent = out.intent;
  safety_in_.glove_t_us = frame.t_us;
  safety_in_.frame_now_us = now_us;
  safety_in_.reference_set = out.pose.reference_set;
  return out;
}

Pipeline::Decision Pipeline::decide(const Telemetry& telemetry, TimeUs now_us) {
  Decision d;
  const SafetyOutput s = arbiter_.update(safety_in_, telemetry, now_us);
  d.command = s.command;
  d.alarms = s.alarms;
  d.hold_latched = hold_latched_;
  d.reacquiring = reacquisition_.reacquiring();
  if (d.reacquiring && d.command.motion_enabled) {
    // The estimate is not trusted yet: hover as the arbiter does without motion (its altitude
    // target is kept for when motion resumes).
    const double alt = telemetry.altitude_m();
    d.command.forward_m_s = d.command.right_m_s = d.command.down_m_s = d.command.yaw_rate_deg_s = 0.0;
    d.command.altitude_target_m = std::isfinite(alt) ? alt : 0.0;
    d.command.motion_enabled = false;
  }
  return d;
}

HapticDecision Pipeline::haptics(const Telemetry& telemetry, TimeUs now_us) {
  return haptic_.update(telemetry, now_us);
}

void Pipeline::apply(const OperatorInput& in, TimeUs now_us) {
  (void)now_us;
  switch (in.op) {
    case OperatorOp::reset_pose:
      reset_requested_ = true;
      break;
    case OperatorOp::hold:
      hold_latched_ = true;
      break;
    case OperatorOp::takeoff: {
      SafetyArbiterState st = arbiter_.state();
      st.target_valid = true;
      st.altitude_target_m = clamp(in.alt_m, params_.arbiter.min_alt_m, params_.arbiter.max_alt_m);
      arbiter_.set_state(st);
      break;
    }
  }
}

SequenceStats Pipeline::sequence_stats() const {
  return {sequence_.frame_rate_hz(), sequence_.loss_fraction(), sequence_.counters()};
}

}  // namespace g2u
