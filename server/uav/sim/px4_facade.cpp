// PX4-like autopilot facade: command handling with MAV_RESULT codes, offboard stream rules, failsafes.
#include "uav/sim/px4_facade.hpp"

#include <algorithm>
#include <cmath>

namespace g2u::sim {

using mavlink::CommandLong;
using mavlink::MavResult;
using mavlink::PositionTargetFields;

namespace {

constexpr std::size_t kMaxNoticeChars = 127;  // PX4's mavlink_log text; drone-sim chunks it

bool airborne(Phase p) { return p != Phase::on_ground; }

/// The vehicle refused for a reason of state (retry later) or of value (never).
MavResult to_mav(Result r) {
  switch (r) {
    case Result::accepted:
      return MavResult::accepted;
    case Result::denied_bad_value:
      return MavResult::denied;
    default:
      return MavResult::temporarily_rejected;
  }
}

}  // namespace

const char* to_string(FlightMode m) {
  switch (m) {
    case FlightMode::auto_loiter:
      return "AUTO.LOITER";
    case FlightMode::auto_takeoff:
      return "AUTO.TAKEOFF";
    case FlightMode::auto_land:
      return "AUTO.LAND";
    case FlightMode::offboard:
      return "OFFBOARD";
    case FlightMode::posctl:
      return "POSCTL";
  }
  return "unknown";
}

std::uint32_t custom_mode_of(FlightMode m) {
  switch (m) {
    case FlightMode::auto_loiter:
      return mavlink::px4_custom_mode(mavlink::kPx4MainAuto, mavlink::kPx4AutoLoiter);
    case FlightMode::auto_takeoff:
      return mavlink::px4_custom_mode(mavlink::kPx4MainAuto, mavlink::kPx4AutoTakeoff);
    case FlightMode::auto_land:
      return mavlink::px4_custom_mode(mavlink::kPx4MainAuto, mavlink::kPx4AutoLand);
    case FlightMode::offboard:
      return mavlink::px4_custom_mode(mavlink::kPx4MainOffboard);
    case FlightMode::posctl:
      return mavlink::px4_custom_mode(mavlink::kPx4MainPosctl);
  }
  return 0;
}

Px4Facade::Px4Facade(const Px4FacadeParams& p, Multicopter vehicle)
    : p_(p), vehicle_(std::move(vehicle)), home_ned_m_(vehicle_.state().pos_ned_m) {}

void Px4Facade::notice(std::uint8_t severity, std::string text) {
  if (text.size() > kMaxNoticeChars) text.resize(kMaxNoticeChars);
  if (notices_.size() >= 64) notices_.erase(notices_.begin());
  notices_.push_back({now_us_, severity, std::move(text)});
}

std::vector<AutopilotNotice> Px4Facade::take_notices() {
  std::vector<AutopilotNotice> out;
  out.swap(notices_);
  return out;
}

// ---- time and failsafes ------------------------------------------------------------------------

void Px4Facade::advance(TimeUs now_us) {
  if (!started_) {
    started_ = true;
    epoch_us_ = now_us_ = now_us;
    return;
  }
  if (!advance_vehicle(vehicle_, now_us_, now_us)) {
    ++counters_.late_inputs;  // keep our time: the vehicle never runs backwards
    return;
  }
  follow_vehicle_phase();

  if (mode_ == FlightMode::offboard &&
      (!have_setpoint_ || now_us_ - last_setpoint_us_ > seconds_to_us(p_.offboard_loss_s))) {
    ++counters_.offboard_losses;
    notice(mavlink::kSeverityWarning, "Offboard lost: failsafe");
    apply_failsafe(p_.offboard_loss_action == FailsafeAction::land ? FailsafeAction::land
                                                                   : FailsafeAction::hold);
  }
  if (heard_gcs_ && !gcs_lost_ && now_us_ - last_heartbeat_us_ > seconds_to_us(p_.gcs_loss_s)) {
    gcs_lost_ = true;
    ++counters_.gcs_losses;
    notice(mavlink::kSeverityWarning, "GCS connection lost: failsafe");
    if (p_.gcs_loss_action != FailsafeAction::none) apply_failsafe(p_.gcs_loss_action);
  }
}

void Px4Facade::follow_vehicle_phase() {
  const Phase ph = vehicle_.state().phase;
  if (mode_ == FlightMode::auto_takeoff && ph == Phase::in_air) mode_ = FlightMode::auto_loiter;
  // The vehicle started landing on its own (critical battery): PX4 would show LAND.
  if (ph == Phase::landing) mode_ = FlightMode::auto_land;
}

void Px4Facade::apply_failsafe(FailsafeAction a) {
  const bool flying = vehicle_.state().armed && airborne(vehicle_.state().phase);
  if (a == FailsafeAction::land && flying) {
    vehicle_.land();
    mode_ = FlightMode::auto_land;
    return;
  }
  if (flying) vehicle_.hold();
  if (mode_ == FlightMode::offboard || flying) mode_ = FlightMode::auto_loiter;
}

bool Px4Facade::gcs_ok() const {
  return heard_gcs_ && now_us_ - last_heartbeat_us_ <= seconds_to_us(p_.gcs_loss_s);
}

bool Px4Facade::ready() const { return now_us_ - epoch_us_ >= seconds_to_us(p_.ready_after_s); }

bool Px4Facade::stream_ok() const {
  return have_setpoint_ && now_us_ - last_setpoint_us_ <= seconds_to_us(p_.offboard_max_gap_s) &&
         now_us_ - stream_start_us_ >= seconds_to_us(p_.offboard_warmup_s);
}

void Px4Facade::update(TimeUs now_us) { advance(now_us); }

void Px4Facade::pilot_takeover(TimeUs now_us) {
  advance(now_us);
  const MulticopterState& s = vehicle_.state();
  if (s.armed && airborne(s.phase)) vehicle_.hold();  // POSCTL with centred sticks holds position
  mode_ = FlightMode::posctl;
  notice(mavlink::kSeverityWarning, "RC: pilot took over, mode POSCTL");
}

// ---- inputs ------------------------------------------------------------------------------------

void Px4Facade::on_heartbeat(TimeUs now_us) {
  advance(now_us);
  ++counters_.heartbeats;
  if (gcs_lost_) notice(mavlink::kSeverityInfo, "GCS connection regained");
  gcs_lost_ = false;
  heard_gcs_ = true;
  last_heartbeat_us_ = now_us_;
}

SetpointResult Px4Facade::on_setpoint(const PositionTargetFields& sp, TimeUs now_us) {
  advance(now_us);
  ++counters_.setpoints;
  SetpointResult r = SetpointResult::accepted;
  namespace tm = mavlink::type_mask;
  if (sp.coordinate_frame != mavlink::kFrameLocalNed && sp.coordinate_frame != mavlink::kFrameBodyNed) {
    r = SetpointResult::rejected_frame;
  } else if ((sp.type_mask & tm::kVelocity) != 0 || (sp.type_mask & tm::kPosition) != tm::kPosition ||
             (sp.type_mask & tm::kAcceleration) != tm::kAcceleration) {
    r = SetpointResult::rejected_mask;
  } else if (!std::isfinite(sp.vx_m_s) || !std::isfinite(sp.vy_m_s) || !std::isfinite(sp.vz_m_s) ||
             !std::isfinite(sp.yaw_rate_rad_s)) {
    r = SetpointResult::rejected_value;
  }
  if (r != SetpointResult::accepted) {
    ++counters_.setpoints_rejected;
    return r;
  }
  VelocitySetpoint v{sp.vx_m_s, sp.vy_m_s, sp.vz_m_s, 0.0};
  if (sp.coordinate_frame == mavlink::kFrameLocalNed) {  // LOCAL_NED -> body (heading only)
    const double yaw = vehicle_.state().yaw_rad, c = std::cos(yaw), s = std::sin(yaw);
    v.forward_m_s = c * sp.vx_m_s + s * sp.vy_m_s;
    v.right_m_s = -s * sp.vx_m_s + c * sp.vy_m_s;
  }
  if ((sp.type_mask & tm::kYawRate) == 0)
    v.yaw_rate_deg_s = static_cast<double>(sp.yaw_rate_rad_s) * kRadToDeg;
  if (!have_setpoint_ || now_us_ - last_setpoint_us_ > seconds_to_us(p_.offboard_max_gap_s)) {
    stream_start_us_ = now_us_;  // a new stream begins
  }
  have_setpoint_ = true;
  last_setpoint_us_ = now_us_;
  setpoint_ = v;
  if (mode_ == FlightMode::offboard) vehicle_.set_velocity(setpoint_);
  return r;
}

MavResult Px4Facade::on_command(const CommandLong& c, TimeUs now_us) {
  advance(now_us);
  ++counters_.commands;
  MavResult r = MavResult::unsupported;
  switch (c.command) {
    case mavlink::kCmdComponentArmDisarm:
      r = handle_arm(c);
      break;
    case mavlink::kCmdNavTakeoff:
      r = handle_takeoff(c);
      break;
    case mavlink::kCmdNavLand:
      r = handle_land();
      break;
    case mavlink::kCmdDoSetMode:
      r = handle_set_mode(c);
      break;
    case mavlink::kCmdDoGripper:
      r = handle_gripper(c);
      break;
    case mavlink::kCmdSetMessageInterval:
      r = intervals_.set(c.param[0], c.param[1]) ? MavResult::accepted : MavResult::denied;
      break;
    case mavlink::kCmdRequestMessage:  // drone-sim sends the message when accepted
      if (!std::isfinite(c.param[0]) || c.param[0] < 0) {
        r = MavResult::denied;
      } else {
        r = c.param[0] == mavlink::HomePosition::kId && !ready() ? MavResult::failed : MavResult::accepted;
      }
      break;
    default:
      break;
  }
  return r;
}

MavResult Px4Facade::handle_arm(const CommandLong& c) {
  const float action = c.param[0];
  const bool force = c.param[1] == mavlink::kArmDisarmForce;
  if (action == 0.0f) {
    const Result r = vehicle_.disarm(force);
    if (r != Result::accepted) notice(mavlink::kSeverityWarning, "Disarming denied: not landed");
    return to_mav(r);
  }
  if (action != 1.0f) return MavResult::denied;
  if (vehicle_.state().armed) return MavResult::accepted;
  // PX4 reports each health failure, then one summary line (51 characters: two STATUSTEXT chunks).
  constexpr const char* kDenied = "Arming denied: Resolve system health failures first";
  if (!force && !ready()) {
    notice(mavlink::kSeverityCritical, "Preflight Fail: vertical velocity unstable");
    notice(mavlink::kSeverityCritical, kDenied);
    return MavResult::denied;
  }
  if (!force && p_.require_gcs_for_arming && !gcs_ok()) {
    notice(mavlink::kSeverityCritical, kDenied);
    return MavResult::temporarily_rejected;
  }
  if (!force && mode_ == FlightMode::offboard && !stream_ok()) {
    notice(mavlink::kSeverityWarning, "Arming denied: offboard signal lost");
    return MavResult::temporarily_rejected;
  }
  const Result r = vehicle_.arm();
  if (r == Result::denied_battery_low) notice(mavlink::kSeverityWarning, "Arming denied: battery critical");
  if (r == Result::denied_in_air) notice(mavlink::kSeverityWarning, "Arming denied: not landed");
  if (r == Result::accepted && mode_ == FlightMode::offboard) vehicle_.set_velocity(setpoint_);
  return r == Result::accepted ? MavResult::accepted : MavResult::temporarily_rejected;
}

MavResult Px4Facade::handle_takeoff(const CommandLong& c) {
  const double alt = std::isnan(c.param[6]) ? p_.default_takeoff_alt_m : c.param[6];
  const Result r = vehicle_.takeoff(alt);
  if (r == Result::accepted) mode_ = FlightMode::auto_takeoff;
  return to_mav(r);
}

MavResult Px4Facade::handle_land() {
  const Result r = vehicle_.land();
  if (r == Result::accepted) mode_ = FlightMode::auto_land;
  return to_mav(r);
}

MavResult Px4Facade::enter_offboard() {
  if (!stream_ok()) {
    notice(mavlink::kSeverityWarning, "Offboard not available: no setpoints");
    return MavResult::temporarily_rejected;
  }
  const Phase ph = vehicle_.state().phase;
  if (vehicle_.state().armed && (ph == Phase::taking_off || ph == Phase::landing)) vehicle_.hold();
  mode_ = FlightMode::offboard;
  vehicle_.set_velocity(setpoint_);
  return MavResult::accepted;
}

MavResult Px4Facade::handle_set_mode(const CommandLong& c) {
  if (!std::isfinite(c.param[0]) || !std::isfinite(c.param[1]) || !std::isfinite(c.param[2])) {
    return MavResult::denied;
  }
  if ((static_cast<int>(c.param[0]) & mavlink::kModeFlagCustomModeEnabled) == 0) return MavResult::denied;
  const int main = static_cast<int>(c.param[1]), sub = static_cast<int>(c.param[2]);
  const MulticopterState& s = vehicle_.state();
  const bool flying = s.armed && airborne(s.phase);
  if (main == mavlink::kPx4MainOffboard) return enter_offboard();
  if (main == mavlink::kPx4MainAuto && sub == mavlink::kPx4AutoLoiter) {
    if (flying) vehicle_.hold();
    mode_ = FlightMode::auto_loiter;
    return MavResult::accepted;
  }
  if (main == mavlink::kPx4MainAuto && sub == mavlink::kPx4AutoLand) {
    if (flying) vehicle_.land();
    mode_ = FlightMode::auto_land;
    return MavResult::accepted;
  }
  if (main == mavlink::kPx4MainAuto && sub == mavlink::kPx4AutoTakeoff) {
    const Result r = vehicle_.takeoff(p_.default_takeoff_alt_m);
    if (r == Result::accepted) mode_ = FlightMode::auto_takeoff;
    return to_mav(r);
  }
  if (main == mavlink::kPx4MainAuto) return MavResult::unsupported;  // missions, RTL...: not simulated
  if (main >= mavlink::kPx4MainManual && main <= mavlink::kPx4MainRattitude) {
    notice(mavlink::kSeverityWarning, "Mode denied: no manual control");  // RC modes without RC
    return MavResult::temporarily_rejected;
  }
  return MavResult::denied;
}

MavResult Px4Facade::handle_gripper(const CommandLong& c) {
  const float id = c.param[0], action = c.param[1];
  if (!(id >= 1.0f && id <= static_cast<float>(p_.gripper_count)) || std::floor(id) != id) {
    return MavResult::denied;
  }
  if (action != 0.0f && action != 1.0f) return MavResult::denied;
  return to_mav(vehicle_.gripper(action == 1.0f ? GripperAction::close : GripperAction::open));
}

// ---- outputs -----------------------------------------------------------------------------------

Px4Status Px4Facade::px4_status() const {
  Px4Status st;
  const MulticopterState& s = vehicle_.state();
  st.armed = s.armed;
  st.base_mode = static_cast<std::uint8_t>(mavlink::kModeFlagCustomModeEnabled |
                                           (s.armed ? mavlink::kModeFlagSafetyArmed : 0));
  st.mode = mode_;
  st.custom_mode = custom_mode_of(mode_);
  st.system_status = s.armed ? mavlink::kStateActive : mavlink::kStateStandby;
  switch (s.phase) {
    case Phase::on_ground:
      st.landed_state = mavlink::kLandedOnGround;
      break;
    case Phase::in_air:
      st.landed_state = mavlink::kLandedInAir;
      break;
    case Phase::taking_off:
      st.landed_state = mavlink::kLandedTakeoff;
      break;
    case Phase::landing:
      st.landed_state = mavlink::kLandedLanding;
      break;
  }
  st.mode_name = to_string(mode_);
  st.gcs_link_ok = gcs_ok();
  st.offboard_stream_ok = stream_ok();
  const bool battery_ok = vehicle_.telemetry().battery_pct >= vehicle_.params().battery_critical_pct;
  st.prearm_ok = ready() && (!p_.require_gcs_for_arming || gcs_ok()) && battery_ok;
  st.ekf_flags = ready() ? kEkfFlagsReady : kEkfFlagsNoPosition;
  st.home_set = ready();
  st.home_ned_m = home_ned_m_;
  st.gps_fix_type = ready() ? mavlink::kGpsFix3d : mavlink::kGpsNoFix;
  st.gps_satellites = static_cast<std::uint8_t>(ready() ? std::clamp(p_.gps_satellites, 0, 254) : 0);
  st.now_us = now_us_;
  return st;
}

Telemetry Px4Facade::telemetry() const {
  Telemetry t = vehicle_.telemetry();
  t.now_us = now_us_;
  t.mode = to_string(mode_);
  return t;
}

}  // namespace g2u::sim
