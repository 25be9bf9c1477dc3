// --uav ros:driver: cmd_vel / takeoff / land out, odom in, on the console's loop.
#include "uav/ros/driver_link.hpp"

#include <cmath>
#include <cstdio>
#include <mutex>

#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <std_msgs/Empty.h>
#include <asio/post.hpp>

#include "common/clock.hpp"
#include "uav/ros/frames.hpp"
#include "uav/ros/link_base.hpp"

namespace g2u::uav::roslink {

namespace {

constexpr TimeUs kSetpointStoppedUs =
    3'000'000;                      // no setpoint for 3 s: stop streaming (the driver's own timeout)
constexpr double kLanded_m = 0.15;  // height above the take-off point that counts as landed
constexpr TimeUs kTakeoffClimbUs = 5'000'000;  // no climb of kAirborne_m within 5 s: takeoff failed

class DriverLink final : public RosLinkBase {
 public:
  DriverLink(asio::io_context& io, RosOptions options)
      : RosLinkBase(io, std::move(options), "driver", kTakeoffClimbUs, "the takeoff message") {}
  ~DriverLink() override { stop(); }

  void start(TelemetryHandler on_telemetry) override {
    last_.mode = "ROS driver";
    RosLinkBase::start(std::move(on_telemetry));
  }

  void request(Action action, double param, ActionDone done) override {
    const ActionResult r = act(action, param);
    if (done) done(r);
  }

  LinkHealth health() const override {
    return health_with(last_odom_us_ == 0 && master_up_ ? "; no odometry yet" : "");
  }

  VehicleStatus vehicle_status() const override {
    VehicleStatus v;
    v.flight_phase = phase_;
    v.takeoff_state = takeoff_state_;
    v.takeoff_target_m = takeoff_target_m_;
    v.prearm = {Check::na, "driver convention: no pre-arm report"};
    v.estimator = {last_odom_us_ > 0 ? Check::ok : Check::unknown,
                   last_odom_us_ > 0 ? "odometry" : "no odometry yet"};
    v.home = {Check::na, "driver convention: the odometry origin"};
    v.gps = {Check::na, "driver convention: no GPS report"};
    return v;
  }

  // --- RosClient: worker thread ---------------------------------------------------------------

  void connect(ros::NodeHandle& nh) override {
    std::lock_guard lock(ros_mutex_);
    cmd_vel_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 1);
    takeoff_ = nh.advertise<std_msgs::Empty>("takeoff", 1);
    land_ = nh.advertise<std_msgs::Empty>("land", 1);
    odom_ = nh.subscribe<nav_msgs::Odometry>(
        "odom", 10, boost::function<void(const nav_msgs::Odometry::ConstPtr&)>([this](const auto& m) {
          // Spinner thread: copy and hand over to the loop; nothing else happens here.
          const TimeUs at = monotonic_now_us();
          asio::post(io_, [this, m, at] { on_odom(*m, at); });
        }));
    expected_ = {{odom_.getTopic(), "nav_msgs/Odometry"}, {cmd_vel_.getTopic(), "geometry_msgs/Twist"}};
    asio::post(io_, [this, odom = odom_.getTopic()] { odom_name_ = odom; });
    joined("cmd_vel " + cmd_vel_.getTopic() + ", takeoff " + takeoff_.getTopic() + ", land " +
           land_.getTopic() + ", odom " + odom_.getTopic());
  }

  void disconnect() override {
    std::lock_guard lock(ros_mutex_);
    cmd_vel_.shutdown();
    takeoff_.shutdown();
    land_.shutdown();
    odom_.shutdown();
  }

 private:
  void tick(TimeUs now) override {
    const bool ok = master_up_ && last_odom_us_ > 0 &&
                    now - last_odom_us_ < static_cast<TimeUs>(options_.link_timeout_s * 1e6);
    char lost[160];
    std::snprintf(lost, sizeof lost, "ros: link lost: no odometry on %s for %.1f s", odom_name_.c_str(),
                  options_.link_timeout_s);
    if (!follow_link(ok, now, "ros: link up (odometry on " + odom_name_ + ")", lost)) return;
    follow_takeoff(height(), now);
    follow_landing();
    if (armed_ && phase_ == "flying" && now - setpoint_us_ < kSetpointStoppedUs) publish_velocity(now, true);
  }

  bool publish_empty(ros::Publisher& p, std::string& why) {
    std::unique_lock lock(ros_mutex_, std::try_to_lock);  // never wait on the worker
    if (!lock.owns_lock()) {
      why = "joining the ROS master: try again";
      return false;
    }
    if (!p) {
      why = "not joined to the ROS master";
      return false;
    }
    if (p.getNumSubscribers() == 0) {
      why = "nothing subscribes to " + p.getTopic();
      return false;
    }
    p.publish(std_msgs::Empty());
    ++messages_out_;
    return true;
  }

  ActionResult act(Action a, double param) {
    const std::string name = to_string(a);
    if (!last_.link_ok)
      return answer(false, "not_connected", name + " refused: no odometry from the vehicle");
    std::string why;
    switch (a) {
      case Action::arm:
        if (phase_ == "ground") ground_z_ = odom_z_;
        armed_ = true;
        last_.armed = true;
        return answer(true, "accepted",
                      "arm accepted (the driver convention has no arming: cmd_vel streams once flying)");
      case Action::disarm:
        if (phase_ != "ground")
          return answer(false, "denied", "disarm refused: the vehicle is in the air (land first)");
        armed_ = false;
        last_.armed = false;
        return answer(true, "accepted", "disarm accepted");
      case Action::takeoff:
        if (!armed_) return answer(false, "denied", "takeoff refused: arm first");
        if (phase_ != "ground") return answer(false, "denied", "takeoff refused: the vehicle is " + phase_);
        if (!publish_empty(takeoff_, why)) return answer(false, "no_subscriber", "takeoff refused: " + why);
        ground_z_ = odom_z_;
        phase_ = "taking_off";
        takeoff_state_ = "requested";
        takeoff_target_m_ = param;
        takeoff_us_ = monotonic_now_us();
        return answer(true, "accepted", "takeoff sent (the driver climbs to its own altitude)");
      case Action::land:
        if (phase_ == "ground") return answer(false, "denied", "land refused: the vehicle is on the ground");
        if (!publish_empty(land_, why)) return answer(false, "no_subscriber", "land refused: " + why);
        phase_ = "landing";
        return answer(true, "accepted", "land sent");
      case Action::hold:
        if (phase_ == "landing")
          return answer(false, "denied", "hold refused: a driver's landing cannot be interrupted");
        if (phase_ == "ground") return answer(false, "denied", "hold refused: the vehicle is on the ground");
        setpoint_.motion_enabled = false;  // zero velocity until the next setpoint from the engine
        return answer(true, "accepted",
                      phase_ == "taking_off" ? "hold: the takeoff ends in a hover" : "hold: zero velocity");
      case Action::gripper_close:
      case Action::gripper_open:
        return answer(false, "unsupported", name + " refused: the driver convention has no gripper");
    }
    return answer(false, "invalid", name + ": unknown action");
  }

  void on_odom(const nav_msgs::Odometry& m, TimeUs at) {
    if (!running_) return;
    const auto& p = m.pose.pose.position;
    const auto& o = m.pose.pose.orientation;
    const auto& v = m.twist.twist.linear;
    const Quat q{o.w, o.x, o.y, o.z};
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !finite(q) ||
        !std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
      ++errors_in_;  // a NaN position or a non-unit quaternion: refused, counted
      return;
    }
    ++messages_in_;
    last_odom_us_ = at;
    odom_z_ = p.z;
    if (!ground_known_) {
      ground_z_ = p.z;
      ground_known_ = true;
    }
    last_.now_us = at;
    last_.link_ok = master_up_;
    last_.pos_ned_m = enu_to_ned({p.x, p.y, p.z});
    // REP 105: the twist is in the child frame (body FLU); the console wants world NED.
    last_.vel_ned_m_s = enu_to_ned(rotate(q, {v.x, v.y, v.z}));
    const Euler e = ned_attitude_of_enu(q);
    last_.roll_rad = e.roll_rad;
    last_.pitch_rad = e.pitch_rad;
    last_.yaw_rad = e.yaw_rad;
    last_.armed = armed_;
    last_.landed =
        phase_ == "ground" && height() < kAirborne_m ? LandedState::on_ground : LandedState::in_air;
    if (on_telemetry_) on_telemetry_(last_);
  }

  double height() const { return odom_z_ - ground_z_; }

  /// The driver convention reports no landed state: a landing ends near the take-off height, settled.
  void follow_landing() {
    if (phase_ != "landing" || height() >= kLanded_m || std::abs(last_.vel_ned_m_s.z) >= kSettled_m_s) return;
    phase_ = "ground";
    armed_ = false;  // as an autopilot's auto-disarm: arm again to fly again
    last_.armed = false;
    last_.landed = LandedState::on_ground;
    emit_event({LinkEvent::Kind::landed, mavlink::kSeverityInfo, "landed"});
  }

  ros::Publisher takeoff_, land_;  // the worker's, as cmd_vel_
  ros::Subscriber odom_;

  std::string odom_name_ = "odom";
  TimeUs last_odom_us_ = 0;
  double odom_z_ = 0.0;
  bool ground_known_ = false;
  bool armed_ = false;
};

}  // namespace

std::unique_ptr<UavLink> make_driver_link(asio::io_context& io, const RosOptions& options) {
  return std::make_unique<DriverLink>(io, options);
}

}  // namespace g2u::uav::roslink
