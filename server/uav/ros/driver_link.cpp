// --uav ros:driver: cmd_vel / takeoff / land out, odom in, on the console's loop.
#include "uav/ros/driver_link.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <mutex>

#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <std_msgs/Empty.h>
#include <asio/post.hpp>
#include <asio/steady_timer.hpp>

#include "common/clock.hpp"
#include "uav/ros/frames.hpp"
#include "uav/ros/ros_node.hpp"

namespace g2u::uav::roslink {

namespace {

constexpr auto kTickPeriod = std::chrono::milliseconds(50);  // cmd_vel stream: 20 Hz, as MAVLink
constexpr TimeUs kSetpointStaleUs = 500'000;                 // no new setpoint for 0.5 s: zero velocity
constexpr TimeUs kSetpointStoppedUs = 3'000'000;  // for 3 s: stop streaming (the driver's own timeout)
constexpr double kMaxSpeed_m_s = 15.0;            // last-resort clamps, as the MAVLink link
constexpr double kMaxYawRate_deg_s = 180.0;
constexpr double kAirborne_m = 0.3;            // height above the take-off point that counts as airborne
constexpr double kLanded_m = 0.15;             // ... and as landed
constexpr double kSettled_m_s = 0.15;          // vertical speed of a finished climb or touchdown
constexpr TimeUs kTakeoffClimbUs = 5'000'000;  // no climb of kAirborne_m within 5 s: takeoff failed

ActionResult answer(bool ok, const std::string& code, const std::string& message) {
  return {ok, code, message};
}

class DriverLink final : public UavLink, public RosClient {
 public:
  DriverLink(asio::io_context& io, RosOptions options) : io_(io), timer_(io), options_(std::move(options)) {}
  ~DriverLink() override { stop(); }

  std::string kind() const override { return "ros"; }

  void start(TelemetryHandler on_telemetry) override {
    on_telemetry_ = std::move(on_telemetry);
    running_ = true;
    last_.mode = "ROS driver";
    node_ = RosNode::instance(options_);  // std::runtime_error: a start error, as every link's
    node_->add(this);
    schedule();
  }

  void stop() override {
    running_ = false;
    timer_.cancel();
    if (node_) {
      node_->remove(this);
      node_.reset();
    }
  }

  void set_setpoint(const FlightCommand& cmd, TimeUs now_us) override {
    setpoint_ = cmd;
    setpoint_us_ = now_us;
  }

  void request(Action action, double param, ActionDone done) override {
    const ActionResult r = act(action, param);
    if (done) done(r);
  }

  Telemetry telemetry() const override { return last_; }

  LinkHealth health() const override {
    LinkHealth h;
    h.connected = last_.link_ok;
    h.messages_in = odom_in_;
    h.messages_out = messages_out_;
    h.errors_in = errors_in_;
    h.reconnects = reconnects_;
    const TimeUs now = monotonic_now_us();
    h.setpoint_rate_hz = static_cast<double>(
        std::count_if(sent_us_.begin(), sent_us_.end(), [now](TimeUs t) { return now - t < 1'000'000; }));
    h.detail = "ROS driver: " + master_detail_;
    if (!names_.empty()) h.detail += "; " + names_;
    if (last_odom_us_ == 0 && master_up_) h.detail += "; no odometry yet";
    if (!type_problem_.empty()) h.detail += "; " + type_problem_;
    if (errors_in_ > 0) h.detail += "; " + std::to_string(errors_in_) + " odometry messages refused";
    if (setpoints_skipped_ > 0)
      h.detail += "; " + std::to_string(setpoints_skipped_) + " setpoints skipped while joining the master";
    return h;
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
    std::string names = "cmd_vel " + cmd_vel_.getTopic() + ", takeoff " + takeoff_.getTopic() + ", land " +
                        land_.getTopic() + ", odom " + odom_.getTopic();
    odom_topic_ = odom_.getTopic();
    cmd_topic_ = cmd_vel_.getTopic();
    asio::post(io_, [this, names, odom = odom_topic_] {
      names_ = names;
      odom_name_ = odom;
      ++reconnects_;
    });
  }

  void disconnect() override {
    std::lock_guard lock(ros_mutex_);
    cmd_vel_.shutdown();
    takeoff_.shutdown();
    land_.shutdown();
    odom_.shutdown();
  }

  void topics(const std::vector<ros::master::TopicInfo>& published) override {
    std::string problem;
    for (const ros::master::TopicInfo& t : published) {
      const char* want = t.name == odom_topic_  ? "nav_msgs/Odometry"
                         : t.name == cmd_topic_ ? "geometry_msgs/Twist"
                                                : nullptr;
      if (want && t.datatype != want)
        problem = t.name + " is published as " + t.datatype + ", expected " + want + " (ignored)";
    }
    asio::post(io_, [this, problem] {
      if (problem == type_problem_) return;
      type_problem_ = problem;
      if (!problem.empty())
        emit_event({LinkEvent::Kind::autopilot_text, mavlink::kSeverityError, "ros: " + problem});
    });
  }

  void master_state(bool up, const std::string& detail) override {
    asio::post(io_, [this, up, detail] {
      if (up == master_up_ && detail == master_detail_) return;
      if (up != master_up_)
        emit_event({LinkEvent::Kind::autopilot_text, up ? mavlink::kSeverityInfo : mavlink::kSeverityError,
                    "ros: " + detail});
      master_up_ = up;
      master_detail_ = detail;
    });
  }

 private:
  void schedule() {
    timer_.expires_after(kTickPeriod);
    timer_.async_wait([this](std::error_code ec) {
      if (ec || !running_) return;
      tick(monotonic_now_us());
      schedule();
    });
  }

  void tick(TimeUs now) {
    const bool ok = master_up_ && last_odom_us_ > 0 &&
                    now - last_odom_us_ < static_cast<TimeUs>(options_.link_timeout_s * 1e6);
    if (ok != last_.link_ok) {
      last_.link_ok = ok;
      char b[160];
      std::snprintf(b, sizeof b,
                    ok ? "ros: link up (odometry on %s)" : "ros: link lost: no odometry on %s for %.1f s",
                    odom_name_.c_str(), options_.link_timeout_s);
      emit_event({LinkEvent::Kind::autopilot_text, ok ? mavlink::kSeverityInfo : mavlink::kSeverityError, b});
    }
    if (!ok) {
      // No odometry to carry it: the tick reports the lost link (the engine's alarm and haptic cue).
      last_.now_us = now;
      if (on_telemetry_) on_telemetry_(last_);
      return;
    }
    follow_phase(now);
    if (armed_ && phase_ == "flying" && now - setpoint_us_ < kSetpointStoppedUs) publish_velocity(now);
  }

  /// The setpoint as a body-FLU Twist: zero unless motion is enabled and the setpoint is fresh.
  void publish_velocity(TimeUs now) {
    geometry_msgs::Twist t;
    const FlightCommand& c = setpoint_;
    const bool finite = std::isfinite(c.forward_m_s) && std::isfinite(c.right_m_s) &&
                        std::isfinite(c.down_m_s) && std::isfinite(c.yaw_rate_deg_s);
    if (!finite) ++nonfinite_setpoints_;
    if (c.motion_enabled && finite && now - setpoint_us_ < kSetpointStaleUs) {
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

  bool publish_empty(ros::Publisher& p, std::string& why) {
    std::unique_lock lock(ros_mutex_, std::try_to_lock);  // never wait on the loop (see above)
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
    ++odom_in_;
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

  void follow_phase(TimeUs now) {
    const double h = height();
    const double vz = -last_.vel_ned_m_s.z;
    char b[96];
    if (phase_ == "taking_off") {
      if (takeoff_state_ == "requested" && h >= kAirborne_m) {
        takeoff_state_ = "climbing";
        emit_event({LinkEvent::Kind::takeoff_climbing, mavlink::kSeverityInfo, "takeoff: climbing"});
      }
      if (h >= kAirborne_m && (std::abs(vz) < kSettled_m_s || h >= 0.9 * takeoff_target_m_)) {
        phase_ = "flying";
        takeoff_state_ = "complete";
        std::snprintf(b, sizeof b, "takeoff complete at %.1f m", h);
        emit_event({LinkEvent::Kind::takeoff_complete, mavlink::kSeverityInfo, b});
      } else if (h < kAirborne_m && now - takeoff_us_ > kTakeoffClimbUs) {
        phase_ = "ground";
        takeoff_state_ = "failed";
        emit_event({LinkEvent::Kind::takeoff_failed, mavlink::kSeverityWarning,
                    "takeoff failed: no climb of 0.3 m within 5 s of the takeoff message"});
      }
    } else if (phase_ == "landing" && h < kLanded_m && std::abs(vz) < kSettled_m_s) {
      phase_ = "ground";
      armed_ = false;  // as an autopilot's auto-disarm: arm again to fly again
      last_.armed = false;
      last_.landed = LandedState::on_ground;
      emit_event({LinkEvent::Kind::landed, mavlink::kSeverityInfo, "landed"});
    }
  }

  asio::io_context& io_;
  asio::steady_timer timer_;
  RosOptions options_;
  std::shared_ptr<RosNode> node_;
  TelemetryHandler on_telemetry_;
  bool running_ = false;

  // ROS objects: made and dropped on the worker, published to from the loop.
  std::mutex ros_mutex_;
  std::uint64_t setpoints_skipped_ = 0;  ///< loop: setpoints not sent while the worker held the mutex
  ros::Publisher cmd_vel_, takeoff_, land_;
  ros::Subscriber odom_;
  std::string odom_topic_, cmd_topic_;  // set on the worker before the loop reads them via names_

  // Loop state.
  bool master_up_ = false;
  std::string master_detail_ = "joining the ROS master";
  std::string names_;
  std::string odom_name_ = "odom";
  std::string type_problem_;
  Telemetry last_;
  TimeUs last_odom_us_ = 0;
  double odom_z_ = 0.0, ground_z_ = 0.0;
  bool ground_known_ = false;
  bool armed_ = false;
  std::string phase_ = "ground";
  std::string takeoff_state_ = "none";
  double takeoff_target_m_ = 0.0;
  TimeUs takeoff_us_ = 0;
  FlightCommand setpoint_;
  TimeUs setpoint_us_ = 0;
  std::uint64_t odom_in_ = 0, messages_out_ = 0, errors_in_ = 0, reconnects_ = 0, nonfinite_setpoints_ = 0;
  std::deque<TimeUs> sent_us_;
};

}  // namespace

std::unique_ptr<UavLink> make_driver_link(asio::io_context& io, const RosOptions& options) {
  return std::make_unique<DriverLink>(io, options);
}

}  // namespace g2u::uav::roslink
