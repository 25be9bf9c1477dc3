// ArduCopter-like autopilot facade: EKF readiness, ArduCopter modes and arming, GUIDED targets,
// DISARM_DELAY, GUID_TIMEOUT, LAND and RTL, with ArduPilot's MAV_RESULT codes and texts.
#include "uav/sim/arducopter_facade.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace g2u::sim {
namespace {

using namespace g2u::mavlink;

constexpr std::size_t kMaxNoticeChars = 50;  // one STATUSTEXT; ArduPilot never chunks
constexpr double kNever = 1e9;               // s: the model's own disarm timers (the facade owns them)

/// The vehicle with the facade's rates, and without its own disarm timers (DISARM_DELAY is ours).
Multicopter copter_vehicle(const Multicopter& v, const ArduCopterParams& p) {
  MulticopterParams q = v.params();
  q.preflight_disarm_s = kNever;
  q.auto_disarm_s = kNever;
  if (p.takeoff_climb_m_s > 0) q.takeoff_climb_rate_m_s = p.takeoff_climb_m_s;
  if (p.land_speed_m_s > 0) q.land_descent_rate_m_s = p.land_speed_m_s;
  Multicopter out(q, v.world());
  out.set_state(v.state());
  return out;
}

bool known_mode(std::uint32_t n) {
  switch (static_cast<CopterMode>(n)) {
    case CopterMode::stabilize:
    case CopterMode::alt_hold:
    case CopterMode::auto_mission:
    case CopterMode::guided:
    case CopterMode::loiter:
    case CopterMode::rtl:
    case CopterMode::land:
    case CopterMode::brake:
      return n <= 255;
  }
  return false;
}

/// Mode::requires_GPS().
bool requires_position(CopterMode m) {
  return m == CopterMode::auto_mission || m == CopterMode::guided || m == CopterMode::loiter ||
         m == CopterMode::rtl || m == CopterMode::brake;
}

/// Mode::allows_arming() from a ground station (AUTO: not without AUTO_OPTIONS).
bool armable(CopterMode m) {
  return m == CopterMode::stabilize || m == CopterMode::alt_hold || m == CopterMode::guided ||
         m == CopterMode::loiter;
}

}  // namespace

const char* to_string(CopterMode m) {
  switch (m) {
    case CopterMode::stabilize:
      return "STABILIZE";
    case CopterMode::alt_hold:
      return "ALT_HOLD";
    case CopterMode::auto_mission:
      return "AUTO";
    case CopterMode::guided:
      return "GUIDED";
    case CopterMode::loiter:
      return "LOITER";
    case CopterMode::rtl:
      return "RTL";
    case CopterMode::land:
      return "LAND";
    case CopterMode::brake:
      return "BRAKE";
  }
  return "unknown";
}

ArduCopterFacade::ArduCopterFacade(const ArduCopterParams& p, const Multicopter& vehicle)
    : p_(p), vehicle_(copter_vehicle(vehicle, p)), home_ned_m_(vehicle_.state().pos_ned_m) {}

void ArduCopterFacade::notice(std::uint8_t severity, std::string text) {
  if (text.size() > kMaxNoticeChars) text.resize(kMaxNoticeChars);
  if (notices_.size() >= 64) notices_.erase(notices_.begin());
  notices_.push_back({now_us_, severity, std::move(text)});
}

std::vector<AutopilotNotice> ArduCopterFacade::take_notices() {
  std::vector<AutopilotNotice> out;
  out.swap(notices_);
  return out;
}

bool ArduCopterFacade::ekf_ready() const {
  return started_ && now_us_ - epoch_us_ >= seconds_to_us(p_.ekf_ready_s);
}

bool ArduCopterFacade::gcs_ok() const {
  return heard_gcs_ && now_us_ - last_heartbeat_us_ <= seconds_to_us(p_.gcs_timeout_s);
}

bool ArduCopterFacade::flying() const {
  return vehicle_.state().armed && vehicle_.state().phase != Phase::on_ground;
}

void ArduCopterFacade::disarmed() {
  notice(kSeverityInfo, "Disarming motors");
  was_armed_ = false;
  velocity_control_ = false;
  rtl_landing_ = false;
}

// ---- time and timers ---------------------------------------------------------------------------

void ArduCopterFacade::advance(TimeUs now_us) {
  if (!started_) {
    started_ = true;
    epoch_us_ = now_us_ = now_us;
  } else if (!advance_vehicle(vehicle_, now_us_, now_us)) {
    ++counters_.late_inputs;  // keep our time: the vehicle never runs backwards
    return;
  }
  const MulticopterState& s = vehicle_.state();
  if (!ekf_announced_ && ekf_ready()) {
    ekf_announced_ = true;
    home_ned_m_ = s.pos_ned_m;  // home is set where the EKF first has a position
    notice(kSeverityInfo, "EKF3 IMU0 is using GPS");
  }
  if (was_armed_ && !s.armed) disarmed();  // e.g. cut by a forced disarm in the air
  // The vehicle started landing on its own (critical battery): ArduCopter would show LAND.
  if (s.phase == Phase::landing && mode_ != CopterMode::land && mode_ != CopterMode::rtl) {
    mode_ = CopterMode::land;
  }
  const bool on_ground_armed = s.armed && s.phase == Phase::on_ground;
  // LAND (and RTL's final descent) disarm as soon as the land detector says landed.
  if (on_ground_armed && (mode_ == CopterMode::land || (mode_ == CopterMode::rtl && rtl_landing_))) {
    vehicle_.disarm();
    disarmed();
    return;
  }
  if (mode_ == CopterMode::rtl) run_rtl();
  // GUID_TIMEOUT: velocity control without a fresh target stops (zero velocity).
  if (mode_ == CopterMode::guided && velocity_control_ && !guided_stopped_ && s.phase == Phase::in_air &&
      now_us_ - last_target_us_ > seconds_to_us(p_.guided_timeout_s)) {
    guided_stopped_ = true;
    ++counters_.guided_timeouts;
    vehicle_.set_velocity({});
  }
  // DISARM_DELAY: armed on the ground (motors at idle) this long disarms.
  if (!on_ground_armed) {
    ground_idle_since_us_ = now_us_;
  } else if (p_.disarm_delay_s > 0 && now_us_ - ground_idle_since_us_ >= seconds_to_us(p_.disarm_delay_s)) {
    ++counters_.auto_disarms;
    vehicle_.disarm();
    disarmed();
  }
}

void ArduCopterFacade::update(TimeUs now_us) { advance(now_us); }

void ArduCopterFacade::run_rtl() {
  if (!flying() || rtl_landing_ || vehicle_.state().phase != Phase::in_air) return;
  // Climb to RTL_ALT, fly home at that altitude, then land (RTL_ALT_FINAL 0).
  const MulticopterState& s = vehicle_.state();
  const double k = vehicle_.params().position_gain_1_s;
  const double alt = home_ned_m_.z - s.pos_ned_m.z;
  const double climb = std::clamp(k * (p_.rtl_alt_m - alt), 0.0, p_.takeoff_climb_m_s);
  const double dn = home_ned_m_.x - s.pos_ned_m.x, de = home_ned_m_.y - s.pos_ned_m.y;
  const double d = std::hypot(dn, de);
  const bool climbing = p_.rtl_alt_m - alt > 0.5;
  if (!climbing && d < 0.3) {
    vehicle_.land();
    rtl_landing_ = true;
    return;
  }
  double vn = 0, ve = 0;
  if (!climbing && d > 0) {
    const double speed = std::min(p_.rtl_speed_m_s, k * d);
    vn = dn / d * speed;
    ve = de / d * speed;
  }
  const double c = std::cos(s.yaw_rad), sn = std::sin(s.yaw_rad);
  vehicle_.set_velocity({c * vn + sn * ve, -sn * vn + c * ve, -climb, 0.0});
}

// ---- inputs ------------------------------------------------------------------------------------

void ArduCopterFacade::on_heartbeat(TimeUs now_us) {
  advance(now_us);
  ++counters_.heartbeats;
  heard_gcs_ = true;  // FS_GCS_ENABLE 0: losing the GCS changes nothing but gcs_link_ok
  last_heartbeat_us_ = now_us_;
}

SetpointResult ArduCopterFacade::on_setpoint(const PositionTargetFields& sp, TimeUs now_us) {
  advance(now_us);
  ++counters_.setpoints;
  if (mode_ != CopterMode::guided) {  // handle_set_position_target_local_ned: GUIDED only
    ++counters_.setpoints_ignored;
    return SetpointResult::ignored_mode;
  }
  SetpointResult r = SetpointResult::accepted;
  const std::uint8_t f = sp.coordinate_frame;
  const bool body = f == kFrameBodyNed || f == kFrameBodyOffsetNed;
  const bool pos_ignore = (sp.type_mask & type_mask::kPosition) == type_mask::kPosition;
  const bool vel_ignore = (sp.type_mask & type_mask::kVelocity) == type_mask::kVelocity;
  if (!body && f != kFrameLocalNed && f != kFrameLocalOffsetNed) {
    r = SetpointResult::rejected_frame;  // ArduCopter: "input is not valid so stop"
  } else if (!pos_ignore || vel_ignore) {
    r = SetpointResult::rejected_mask;  // position targets: not simulated; no velocity: nothing to follow,
                                        // stop
  } else if (!std::isfinite(sp.vx_m_s) || !std::isfinite(sp.vy_m_s) || !std::isfinite(sp.vz_m_s) ||
             !std::isfinite(sp.yaw_rate_rad_s)) {
    r = SetpointResult::rejected_value;
  }
  if (r != SetpointResult::accepted) {
    ++counters_.setpoints_rejected;
    if (r == SetpointResult::rejected_frame || (pos_ignore && vel_ignore)) apply_velocity({});
    return r;
  }
  // vx, vy and vz are used together (a masked vz is still read); BODY frames rotate by heading.
  VelocitySetpoint v{sp.vx_m_s, sp.vy_m_s, sp.vz_m_s, 0.0};
  if (!body) {
    const double yaw = vehicle_.state().yaw_rad, c = std::cos(yaw), s = std::sin(yaw);
    v.forward_m_s = c * sp.vx_m_s + s * sp.vy_m_s;
    v.right_m_s = -s * sp.vx_m_s + c * sp.vy_m_s;
  }
  if ((sp.type_mask & type_mask::kYawRate) == 0)
    v.yaw_rate_deg_s = static_cast<double>(sp.yaw_rate_rad_s) * kRadToDeg;
  apply_velocity(v);
  return r;
}

void ArduCopterFacade::apply_velocity(const VelocitySetpoint& v) {
  velocity_control_ = true;
  guided_stopped_ = false;
  last_target_us_ = now_us_;
  const MulticopterState& s = vehicle_.state();
  if (!s.armed) return;  // the target is kept; nothing spins (make_safe_ground_handling)
  if (s.phase == Phase::taking_off) {
    // The takeoff is replaced. Still at the ground without a climb demand: it stays there, armed.
    const double height = takeoff_ground_z_ - s.pos_ned_m.z;
    if (height < p_.ground_tolerance_m && v.down_m_s >= -vehicle_.params().liftoff_climb_m_s) {
      settle_on_ground();
    } else {
      vehicle_.hold();
    }
  }
  if (s.phase == Phase::landing) return;  // an automatic landing owns the vehicle
  vehicle_.set_velocity(v);
}

void ArduCopterFacade::settle_on_ground() {
  MulticopterState s = vehicle_.state();
  s.phase = Phase::on_ground;
  s.guidance = Guidance::hold;
  s.pos_ned_m.z = takeoff_ground_z_;
  s.hold_pos_ned_m = s.pos_ned_m;
  s.vel_ned_m_s = {};
  s.accel_ned_m_s2 = {};
  s.thrust_ned_m_s2 = {};
  s.yaw_rate_deg_s = 0.0;
  s.setpoint = {};
  s.ground_contact_s = 0.0;
  vehicle_.set_state(s);
}

MavResult ArduCopterFacade::on_command(const CommandLong& c, TimeUs now_us) {
  advance(now_us);
  ++counters_.commands;
  MavResult r = MavResult::unsupported;
  switch (c.command) {
    case kCmdComponentArmDisarm:
      r = handle_arm(c);
      break;
    case kCmdNavTakeoff:
      r = handle_takeoff(c);
      break;
    case kCmdNavLand:
      r = set_mode(static_cast<std::uint32_t>(CopterMode::land));
      break;
    case kCmdDoSetMode:
      // Only custom modes: there is no mapping from MAVLink's standard modes.
      if (!std::isfinite(c.param[0]) || (static_cast<int>(c.param[0]) & kModeFlagCustomModeEnabled) == 0) {
        r = MavResult::denied;
      } else if (!std::isfinite(c.param[1]) || c.param[1] < 0 || c.param[1] > 255) {
        r = MavResult::failed;
      } else {
        r = set_mode(static_cast<std::uint32_t>(c.param[1]));
      }
      break;
    case kCmdDoGripper:
      r = handle_gripper(c);
      break;
    case kCmdSetMessageInterval:
      r = intervals_.set(c.param[0], c.param[1]) ? MavResult::accepted : MavResult::failed;
      break;
    case kCmdRequestMessage:
      r = handle_request_message(c);
      break;
    default:
      break;
  }
  return r;
}

MavResult ArduCopterFacade::handle_arm(const CommandLong& c) {
  const float action = c.param[0];
  const bool force = c.param[1] == kArmDisarmForce;
  const MulticopterState& s = vehicle_.state();
  if (action == 0.0f) {
    if (!s.armed) return MavResult::accepted;
    if (!force && s.phase != Phase::on_ground) return MavResult::failed;  // only landed, unless forced
    vehicle_.disarm(force);
    disarmed();
    return MavResult::accepted;
  }
  if (action != 1.0f) return MavResult::unsupported;
  if (s.armed) return MavResult::accepted;
  if (!force && !ekf_ready()) {
    notice(kSeverityCritical, "PreArm: Need Position Estimate");
    return MavResult::failed;
  }
  if (!force && !armable(mode_)) {
    notice(kSeverityCritical, std::string("Arm: ") + to_string(mode_) + " mode not armable");
    return MavResult::failed;
  }
  const Result res = vehicle_.arm();
  if (res == Result::denied_battery_low) notice(kSeverityCritical, "PreArm: Battery failsafe");
  if (res != Result::accepted) return MavResult::failed;
  notice(kSeverityInfo, "Arming motors");
  was_armed_ = true;
  ground_idle_since_us_ = now_us_;
  if (ekf_announced_ && s.phase == Phase::on_ground) home_ned_m_ = s.pos_ned_m;  // home resets on arming
  return MavResult::accepted;
}

MavResult ArduCopterFacade::handle_takeoff(const CommandLong& c) {
  // Mode::do_user_takeoff: armed, landed, a mode with user takeoff (here GUIDED), upwards.
  const MulticopterState& s = vehicle_.state();
  if (mode_ != CopterMode::guided || !s.armed || s.phase != Phase::on_ground) return MavResult::failed;
  const float alt = c.param[6];  // metres above home (MAV_FRAME_GLOBAL_RELATIVE_ALT)
  if (!std::isfinite(alt) || alt <= home_ned_m_.z - s.pos_ned_m.z) return MavResult::failed;  // not downwards
  takeoff_ground_z_ = s.pos_ned_m.z;
  // The model's takeoff altitude is above the ground plane (z = 0); home may be elsewhere.
  if (vehicle_.takeoff(static_cast<double>(alt) - home_ned_m_.z) != Result::accepted) {
    return MavResult::failed;
  }
  velocity_control_ = false;
  return MavResult::accepted;
}

MavResult ArduCopterFacade::handle_gripper(const CommandLong& c) {
  if (!p_.gripper) return MavResult::failed;  // no gripper configured (param1, the instance, is ignored)
  const float action = c.param[1];
  if (action != 0.0f && action != 1.0f) return MavResult::failed;
  const Result r = vehicle_.gripper(action == 1.0f ? GripperAction::close : GripperAction::open);
  return r == Result::accepted ? MavResult::accepted : MavResult::failed;
}

MavResult ArduCopterFacade::handle_request_message(const CommandLong& c) const {
  if (!std::isfinite(c.param[0]) || c.param[0] < 0) return MavResult::failed;
  if (c.param[0] == HomePosition::kId && !ekf_announced_) return MavResult::failed;  // no home yet
  return MavResult::accepted;
}

MavResult ArduCopterFacade::set_mode(std::uint32_t number) {
  if (!known_mode(number)) {
    char text[32];
    std::snprintf(text, sizeof text, "No such mode %u", static_cast<unsigned>(number));
    notice(kSeverityWarning, text);
    return MavResult::failed;
  }
  const auto m = static_cast<CopterMode>(number);
  if (m == mode_) return MavResult::accepted;
  if (requires_position(m) && !ekf_ready()) {
    notice(kSeverityWarning, std::string("Mode change to ") + to_string(m) + " failed: requires position");
    return MavResult::failed;
  }
  if (m == CopterMode::auto_mission) {  // ModeAuto::init: no mission loaded
    notice(kSeverityWarning, "Mode change to AUTO failed: init failed");
    return MavResult::failed;
  }
  enter_mode(m);
  return MavResult::accepted;
}

void ArduCopterFacade::pilot_takeover(TimeUs now_us) {
  advance(now_us);
  enter_mode(CopterMode::loiter);  // the RC flight-mode switch: no position check, LOITER holds
  notice(kSeverityWarning, "RC: pilot took over, mode LOITER");
}

void ArduCopterFacade::enter_mode(CopterMode m) {
  mode_ = m;
  velocity_control_ = false;
  rtl_landing_ = false;
  if (!flying()) return;
  if (m == CopterMode::land) {
    if (vehicle_.state().phase != Phase::landing) vehicle_.land();
    return;
  }
  // GUIDED, LOITER, BRAKE hold position; RTL starts from a hold; STABILIZE and ALT_HOLD have no
  // pilot (no RC in the simulation) and hold too.
  vehicle_.hold();
}

// ---- outputs -----------------------------------------------------------------------------------

AutopilotStatus ArduCopterFacade::status() const {
  AutopilotStatus st;
  const MulticopterState& s = vehicle_.state();
  st.autopilot = kAutopilotArdupilot;
  st.armed = s.armed;
  st.base_mode = kModeFlagCustomModeEnabled | kModeFlagStabilizeEnabled | kModeFlagManualInputEnabled;
  if (requires_position(mode_)) st.base_mode |= kModeFlagGuidedEnabled;
  if (s.armed) st.base_mode |= kModeFlagSafetyArmed;
  st.custom_mode = static_cast<std::uint32_t>(mode_);
  st.mode_name = to_string(mode_);
  st.system_status = s.armed ? kStateActive : kStateStandby;
  switch (s.phase) {
    case Phase::on_ground:
      st.landed_state = kLandedOnGround;
      break;
    case Phase::in_air:
      st.landed_state = kLandedInAir;
      break;
    case Phase::taking_off:
      st.landed_state = kLandedTakeoff;
      break;
    case Phase::landing:
      st.landed_state = kLandedLanding;
      break;
  }
  st.gcs_link_ok = gcs_ok();
  const bool ready = ekf_ready();
  const bool battery_ok = vehicle_.telemetry().battery_pct >= vehicle_.params().battery_critical_pct;
  st.prearm_ok = ready && battery_ok;
  st.ekf_flags = ready ? kEkfFlagsReady : kEkfFlagsNoPosition;
  st.home_set = ekf_announced_;
  st.home_ned_m = home_ned_m_;
  st.gps_fix_type = ready ? kGpsFix3d : kGpsNoFix;
  st.gps_satellites = static_cast<std::uint8_t>(ready ? std::clamp(p_.gps_satellites, 0, 254) : 0);
  st.now_us = now_us_;
  return st;
}

Telemetry ArduCopterFacade::telemetry() const {
  Telemetry t = vehicle_.telemetry();
  t.now_us = now_us_;
  t.mode = to_string(mode_);
  return t;
}

}  // namespace g2u::sim
