// The ROS profiles' shared part (see link_base.hpp).
#include "uav/ros/link_base.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <geometry_msgs/Twist.h>
#include <asio/post.hpp>

#include "common/clock.hpp"
#include "uav/ros/frames.hpp"

namespace g2u::uav::roslink {

namespace {

constexpr auto kTickPeriod = std::chrono::milliseconds(50);  // the setpoint stream: 20 Hz, as MAVLink
constexpr TimeUs kSetpointStaleUs = 500'000;                 // no new setpoint for 0.5 s: zero velocity
constexpr double kMaxSpeed_m_s = 15.0;                       // last-resort clamps, as the MAVLink link
constexpr double kMaxYawRate_deg_s = 180.0;

}  // namespace

RosLinkBase::RosLinkBase(asio::io_context& io, RosOptions options, std::string profile,
                         TimeUs takeoff_climb_us, std::string takeoff_from)
    : io_(io),
      options_(std::move(options)),
      timer_(io),
      profile_(std::move(profile)),
      takeoff_climb_us_(takeoff_climb_us),
      takeoff_from_(std::move(takeoff_from)) {}

void RosLinkBase::start(TelemetryHandler on_telemetry) {
  on_telemetry_ = std::move(on_telemetry);
  running_ = true;
  node_ = RosNode::instance(options_);  // std::runtime_error: a start error, as every link's
  node_->add(this);
  schedule();
}

void RosLinkBase::stop() {
  running_ = false;
  timer_.cancel();
  if (node_) {
    node_->remove(this);
    node_.reset();
  }
}

void RosLinkBase::set_setpoint(const FlightCommand& cmd, TimeUs now_us) {
  setpoint_ = cmd;
  setpoint_us_ = now_us;
}

LinkHealth RosLinkBase::health_with(const std::string& specifics) const {
  LinkHealth h;
  h.connected = last_.link_ok;
  h.messages_in = messages_in_;
  h.messages_out = messages_out_;
  h.errors_in = errors_in_;
  h.reconnects = reconnects_;
  const TimeUs now = monotonic_now_us();
  h.setpoint_rate_hz = static_cast<double>(
      std::count_if(sent_us_.begin(), sent_us_.end(), [now](TimeUs t) { return now - t < 1'000'000; }));
  h.detail = "ROS " + profile_ + ": " + master_detail_;
  if (!names_.empty()) h.detail += "; " + names_;
  h.detail += specifics;
  if (!type_problem_.empty()) h.detail += "; " + type_problem_;
  if (errors_in_ > 0) h.detail += "; " + std::to_string(errors_in_) + " messages refused";
  if (setpoints_skipped_ > 0)
    h.detail += "; " + std::to_string(setpoints_skipped_) + " setpoints skipped while joining the master";
  return h;
}

void RosLinkBase::topics(const std::vector<ros::master::TopicInfo>& published) {
  std::string problem;
  for (const ros::master::TopicInfo& t : published) {
    const auto want = expected_.find(t.name);
    if (want != expected_.end() && t.datatype != want->second)
      problem = t.name + " is published as " + t.datatype + ", expected " + want->second + " (ignored)";
  }
  asio::post(io_, [this, problem] {
    if (problem == type_problem_) return;
    type_problem_ = problem;
    if (!problem.empty())
      emit_event({LinkEvent::Kind::autopilot_text, mavlink::kSeverityError, "ros: " + problem});
  });
}

void RosLinkBase::master_state(bool up, const std::string& detail) {
  asio::post(io_, [this, up, detail] {
    if (up == master_up_ && detail == master_detail_) return;
    if (up != master_up_)
      emit_event({LinkEvent::Kind::autopilot_text, up ? mavlink::kSeverityInfo : mavlink::kSeverityError,
                  "ros: " + detail});
    master_up_ = up;
    master_detail_ = detail;
  });
}

void RosLinkBase::joined(std::string names) {
  asio::post(io_, [this, names = std::move(names)] {
    names_ = names;
    ++reconnects_;
  });
}

void RosLinkBase::schedule() {
  timer_.expires_after(kTickPeriod);
  timer_.async_wait([this](std::error_code ec) {
    if (ec || !running_) return;
    tick(monotonic_now_us());
    schedule();
  });
}

bool RosLinkBase::follow_link(bool ok, TimeUs now, const std::string& up, const std::string& lost) {
  if (ok != last_.link_ok) {
    last_.link_ok = ok;
    emit_event({LinkEvent::Kind::autopilot_text, ok ? mavlink::kSeverityInfo : mavlink::kSeverityError,
                ok ? up : lost});
  }
  if (!ok) {
    last_.now_us = now;
    if (on_telemetry_) on_telemetry_(last_);
  }
  return ok;
}

void RosLinkBase::publish_velocity(TimeUs now, bool may_move) {
  geometry_msgs::Twist t;
  const FlightCommand& c = setpoint_;
  const bool finite = std::isfinite(c.forward_m_s) && std::isfinite(c.right_m_s) &&
                      std::isfinite(c.down_m_s) && std::isfinite(c.yaw_rate_deg_s);
  if (may_move && c.motion_enabled && finite && now - setpoint_us_ < kSetpointStaleUs) {
    const Vec3 flu = frd_to_flu({std::clamp(c.forward_m_s, -kMaxSpeed_m_s, kMaxSpeed_m_s),
                                 std::clamp(c.right_m_s, -kMaxSpeed_m_s, kMaxSpeed_m_s),
                                 std::clamp(c.down_m_s, -kMaxSpeed_m_s, kMaxSpeed_m_s)});
    t.linear.x = flu.x;
    t.linear.y = flu.y;
    t.linear.z = flu.z;
    // Console yaw rate: + clockwise seen from above; REP 103: + counter-clockwise about z up.
    t.angular.z = -std::clamp(c.yaw_rate_deg_s, -kMaxYawRate_deg_s, kMaxYawRate_deg_s) * kDegToRad;
  }
  // The loop never waits for the worker: while it (re)joins the master (advertising can take a
  // second) this setpoint is skipped, counted; the link is not up then anyway.
  std::unique_lock lock(ros_mutex_, std::try_to_lock);
  if (!lock.owns_lock()) {
    ++setpoints_skipped_;
    return;
  }
  if (!cmd_vel_) return;
  cmd_vel_.publish(t);
  ++messages_out_;
  sent_us_.push_back(now);
  while (!sent_us_.empty() && now - sent_us_.front() > 1'000'000) sent_us_.pop_front();
}

void RosLinkBase::follow_takeoff(double height_m, TimeUs now) {
  if (phase_ != "taking_off") return;
  const double vz = -last_.vel_ned_m_s.z;
  if (takeoff_state_ == "requested" && height_m >= kAirborne_m) {
    takeoff_state_ = "climbing";
    emit_event({LinkEvent::Kind::takeoff_climbing, mavlink::kSeverityInfo, "takeoff: climbing"});
  }
  if (height_m >= kAirborne_m && (std::abs(vz) < kSettled_m_s || height_m >= 0.9 * takeoff_target_m_)) {
    phase_ = "flying";
    takeoff_state_ = "complete";
    char b[64];
    std::snprintf(b, sizeof b, "takeoff complete at %.1f m", height_m);
    emit_event({LinkEvent::Kind::takeoff_complete, mavlink::kSeverityInfo, b});
  } else if (height_m < kAirborne_m && now - takeoff_us_ > takeoff_climb_us_) {
    phase_ = "ground";
    takeoff_state_ = "failed";
    char b[128];
    std::snprintf(b, sizeof b, "takeoff failed: no climb of %.1f m within %.0f s of %s", kAirborne_m,
                  static_cast<double>(takeoff_climb_us_) / 1e6, takeoff_from_.c_str());
    emit_event({LinkEvent::Kind::takeoff_failed, mavlink::kSeverityWarning, b});
  }
}

}  // namespace g2u::uav::roslink
