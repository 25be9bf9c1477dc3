// --uav ros:mavros: MAVROS's topics and services on the console's loop (services on a thread).
#include "uav/ros/mavros_link.hpp"

#include <cmath>
#include <condition_variable>
#include <deque>
#include <functional>
#include <limits>
#include <mutex>
#include <thread>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <geometry_msgs/TwistStamped.h>
#include <mavros_msgs/CommandBool.h>
#include <mavros_msgs/CommandLong.h>
#include <mavros_msgs/CommandTOL.h>
#include <mavros_msgs/ExtendedState.h>
#include <mavros_msgs/SetMode.h>
#include <mavros_msgs/State.h>
#include <sensor_msgs/BatteryState.h>
#include <asio/post.hpp>

#include "common/clock.hpp"
#include "uav/ros/frames.hpp"
#include "uav/ros/link_base.hpp"

namespace g2u::uav::roslink {

namespace {

constexpr TimeUs kStateTimeoutUs = 3'000'000;   // mavros/state comes at ~1 Hz
constexpr TimeUs kTakeoffClimbUs = 10'000'000;  // no climb of kAirborne_m within 10 s: failed
constexpr std::uint16_t kMavCmdDoGripper = 211;
constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();

/// MAV_RESULT as words, for refusals.
std::string mav_result(unsigned r) {
  static const char* const kNames[] = {"accepted", "temporarily rejected", "denied",   "unsupported",
                                       "failed",   "in progress",          "cancelled"};
  return r < 7 ? std::string(kNames[r]) + " (MAV_RESULT " + std::to_string(r) + ")"
               : "MAV_RESULT " + std::to_string(r);
}

/// One thread that runs blocking service calls in order; never the loop.
class ServiceThread {
 public:
  ServiceThread() : thread_([this] { run(); }) {}
  ~ServiceThread() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  void post(std::function<void()> job) {
    {
      std::lock_guard lock(mutex_);
      jobs_.push_back(std::move(job));
    }
    wake_.notify_one();
  }

 private:
  void run() {
    std::unique_lock lock(mutex_);
    while (true) {
      wake_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
      if (stopping_) return;
      auto job = std::move(jobs_.front());
      jobs_.pop_front();
      lock.unlock();
      job();
      lock.lock();
    }
  }
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> jobs_;
  bool stopping_ = false;
  std::thread thread_;
};

class MavrosLink final : public RosLinkBase {
 public:
  MavrosLink(asio::io_context& io, RosOptions options)
      : RosLinkBase(io, std::move(options), "mavros", kTakeoffClimbUs, "the accepted takeoff") {}
  ~MavrosLink() override { stop(); }

  void start(TelemetryHandler on_telemetry) override {
    last_.mode = "(MAVROS)";
    services_ = std::make_unique<ServiceThread>();
    RosLinkBase::start(std::move(on_telemetry));
  }

  void stop() override {
    RosLinkBase::stop();
    services_.reset();  // waits for a call under way
  }

  void request(Action action, double param, ActionDone done) override { act(action, param, std::move(done)); }

  LinkHealth health() const override {
    std::string specifics;
    if (state_us_ == 0 && master_up_) specifics += "; no mavros/state yet";
    if (state_us_ > 0 && !fcu_connected_) specifics += "; MAVROS does not hear the autopilot";
    return health_with(specifics);
  }

  VehicleStatus vehicle_status() const override {
    VehicleStatus v;
    v.flight_phase = phase_;
    v.takeoff_state = takeoff_state_;
    v.takeoff_target_m = takeoff_target_m_;
    v.prearm = {Check::na, "MAVROS: the autopilot checks on arming"};
    v.estimator = {pose_us_ > 0 ? Check::ok : Check::unknown,
                   pose_us_ > 0 ? "local position" : "no local_position/pose yet"};
    v.home = {Check::na, "MAVROS: the local origin"};
    v.gps = {Check::na, "MAVROS: not read"};
    return v;
  }

  // --- RosClient: worker thread ---------------------------------------------------------------

  void connect(ros::NodeHandle& nh) override {
    std::lock_guard lock(ros_mutex_);
    cmd_vel_ = nh.advertise<geometry_msgs::Twist>("mavros/setpoint_velocity/cmd_vel_unstamped", 1);
    subs_.clear();
    subs_.push_back(subscribe<mavros_msgs::State>(nh, "mavros/state", &MavrosLink::on_state));
    subs_.push_back(
        subscribe<mavros_msgs::ExtendedState>(nh, "mavros/extended_state", &MavrosLink::on_extended));
    subs_.push_back(
        subscribe<geometry_msgs::PoseStamped>(nh, "mavros/local_position/pose", &MavrosLink::on_pose));
    subs_.push_back(subscribe<geometry_msgs::TwistStamped>(nh, "mavros/local_position/velocity_local",
                                                           &MavrosLink::on_velocity));
    subs_.push_back(subscribe<sensor_msgs::BatteryState>(nh, "mavros/battery", &MavrosLink::on_battery));
    arming_ = nh.serviceClient<mavros_msgs::CommandBool>("mavros/cmd/arming");
    set_mode_ = nh.serviceClient<mavros_msgs::SetMode>("mavros/set_mode");
    takeoff_ = nh.serviceClient<mavros_msgs::CommandTOL>("mavros/cmd/takeoff");
    land_ = nh.serviceClient<mavros_msgs::CommandTOL>("mavros/cmd/land");
    command_ = nh.serviceClient<mavros_msgs::CommandLong>("mavros/cmd/command");
    expected_.clear();
    expected_[cmd_vel_.getTopic()] = "geometry_msgs/Twist";
    expected_[subs_[0].getTopic()] = "mavros_msgs/State";
    expected_[subs_[1].getTopic()] = "mavros_msgs/ExtendedState";
    expected_[subs_[2].getTopic()] = "geometry_msgs/PoseStamped";
    expected_[subs_[3].getTopic()] = "geometry_msgs/TwistStamped";
    expected_[subs_[4].getTopic()] = "sensor_msgs/BatteryState";
    joined("setpoints " + cmd_vel_.getTopic() + ", state " + subs_[0].getTopic() + ", pose " +
           subs_[2].getTopic() + ", services " + arming_.getService() + ", " + set_mode_.getService() +
           ", ...");
  }

  void disconnect() override {
    std::lock_guard lock(ros_mutex_);
    cmd_vel_.shutdown();
    for (ros::Subscriber& s : subs_) s.shutdown();
    subs_.clear();
    for (ros::ServiceClient* c : {&arming_, &set_mode_, &takeoff_, &land_, &command_}) c->shutdown();
  }

 private:
  /// A subscriber whose spinner-thread callback only copies the message onto the loop.
  template <class M>
  ros::Subscriber subscribe(ros::NodeHandle& nh, const std::string& topic,
                            void (MavrosLink::*on)(const M&, TimeUs)) {
    return nh.subscribe<M>(topic, 10,
                           boost::function<void(const typename M::ConstPtr&)>([this, on](const auto& m) {
                             const TimeUs at = monotonic_now_us();
                             asio::post(io_, [this, on, m, at] {
                               if (running_) (this->*on)(*m, at);
                             });
                           }));
  }

  void tick(TimeUs now) override {
    const bool ok = master_up_ && fcu_connected_ && state_us_ > 0 && now - state_us_ < kStateTimeoutUs &&
                    pose_us_ > 0 && now - pose_us_ < static_cast<TimeUs>(options_.link_timeout_s * 1e6);
    if (!follow_link(ok, now, "ros: link up (MAVROS state and local position)",
                     "ros: link lost: no MAVROS state, no autopilot behind MAVROS, or no local position"))
      return;
    follow_takeoff(z_enu_ - ground_z_, now);
    if (phase_ == "landing" && last_.landed == LandedState::on_ground) {
      phase_ = "ground";
      emit_event({LinkEvent::Kind::landed, mavlink::kSeverityInfo, "landed"});
    }
    // PX4 takes OFFBOARD only while setpoints stream: zero velocity streams whenever armed.
    if (last_.armed && phase_ != "landing") publish_velocity(now, phase_ == "flying");
  }

  /// Calls `client` with `srv` on the service thread; `judge` (loop) turns the reply into the answer.
  template <class S>
  void call(ros::ServiceClient MavrosLink::*client, S srv, std::function<ActionResult(const S&)> judge,
            ActionDone done) {
    services_->post([this, client, srv, judge = std::move(judge), done = std::move(done)]() mutable {
      ros::ServiceClient c;
      {
        std::lock_guard lock(ros_mutex_);
        c = this->*client;
      }
      std::string name = c ? c.getService() : "(not joined)";
      // exists() asks the master (up to 1 s); call() then blocks until MAVROS answers.
      const bool there = c && c.exists();
      const bool called = there && c.call(srv);
      asio::post(io_, [this, srv, called, there, name, judge = std::move(judge), done = std::move(done)] {
        ++messages_out_;
        ActionResult r = !there
                             ? answer(false, "not_available", "no service " + name + " (is MAVROS running?)")
                         : !called ? answer(false, "failed", "the call to " + name + " failed")
                                   : judge(srv);
        if (!r.ok)
          emit_event({LinkEvent::Kind::autopilot_text, mavlink::kSeverityWarning, "ros: " + r.message});
        if (done) done(r);
      });
    });
  }

  void set_mode_then_arm(const ActionDone& done) {
    mavros_msgs::SetMode m;
    m.request.custom_mode = options_.mavros_mode;
    call<mavros_msgs::SetMode>(
        &MavrosLink::set_mode_, m,
        [this, done](const mavros_msgs::SetMode& s) mutable {
          if (!s.response.mode_sent)
            return answer(false, "denied", "arm refused: MAVROS did not send mode " + options_.mavros_mode);
          mavros_msgs::CommandBool a;
          a.request.value = true;
          call<mavros_msgs::CommandBool>(
              &MavrosLink::arming_, a,
              [](const mavros_msgs::CommandBool& b) {
                return b.response.success
                           ? answer(true, "accepted", "arm accepted")
                           : answer(false, "denied",
                                    "arm refused by the autopilot: " + mav_result(b.response.result));
              },
              done);
          return answer(true, "pending", "");
        },
        [done](const ActionResult& r) {
          if (!r.ok && done) done(r);  // the mode was refused; otherwise the arming call answers
        });
  }

  void act(Action a, double param, ActionDone done) {
    const std::string name = to_string(a);
    auto reply = [&done](const ActionResult& r) {
      if (done) done(r);
    };
    if (!last_.link_ok) return reply(answer(false, "not_connected", name + " refused: no link to MAVROS"));
    switch (a) {
      case Action::arm:
        return set_mode_then_arm(done);
      case Action::disarm: {
        mavros_msgs::CommandBool b;
        b.request.value = false;
        return call<mavros_msgs::CommandBool>(
            &MavrosLink::arming_, b,
            [](const mavros_msgs::CommandBool& s) {
              return s.response.success
                         ? answer(true, "accepted", "disarm accepted")
                         : answer(false, "denied", "disarm refused: " + mav_result(s.response.result));
            },
            std::move(done));
      }
      case Action::takeoff: {
        if (!last_.armed) return reply(answer(false, "denied", "takeoff refused: arm first"));
        if (phase_ != "ground")
          return reply(answer(false, "denied", "takeoff refused: the vehicle is " + phase_));
        mavros_msgs::CommandTOL t;
        t.request.yaw = t.request.latitude = t.request.longitude = kNaNf;
        t.request.altitude = static_cast<float>(param);
        return call<mavros_msgs::CommandTOL>(
            &MavrosLink::takeoff_, t,
            [this, param](const mavros_msgs::CommandTOL& s) {
              if (!s.response.success)
                return answer(false, "denied",
                              "takeoff refused by the autopilot: " + mav_result(s.response.result));
              ground_z_ = z_enu_;
              phase_ = "taking_off";
              takeoff_state_ = "requested";
              takeoff_target_m_ = param;
              takeoff_us_ = monotonic_now_us();
              return answer(true, "accepted", "takeoff accepted");
            },
            std::move(done));
      }
      case Action::land: {
        if (phase_ == "ground")
          return reply(answer(false, "denied", "land refused: the vehicle is on the ground"));
        mavros_msgs::CommandTOL t;
        t.request.yaw = t.request.latitude = t.request.longitude = kNaNf;
        return call<mavros_msgs::CommandTOL>(
            &MavrosLink::land_, t,
            [this](const mavros_msgs::CommandTOL& s) {
              if (!s.response.success)
                return answer(false, "denied",
                              "land refused by the autopilot: " + mav_result(s.response.result));
              phase_ = "landing";
              return answer(true, "accepted", "land accepted");
            },
            std::move(done));
      }
      case Action::hold:
        if (phase_ == "ground")
          return reply(answer(false, "denied", "hold refused: the vehicle is on the ground"));
        setpoint_.motion_enabled = false;  // zero velocity until the next setpoint
        return reply(answer(true, "accepted", "hold: zero velocity"));
      case Action::gripper_close:
      case Action::gripper_open: {
        mavros_msgs::CommandLong c;
        c.request.command = kMavCmdDoGripper;
        c.request.param1 = 1;                                   // gripper instance
        c.request.param2 = a == Action::gripper_close ? 1 : 0;  // GRIPPER_ACTION_GRAB / _RELEASE
        return call<mavros_msgs::CommandLong>(
            &MavrosLink::command_, c,
            [this, a, name](const mavros_msgs::CommandLong& s) {
              if (!s.response.success)
                return answer(false, "denied", name + " refused: " + mav_result(s.response.result));
              last_.gripper_closed = a == Action::gripper_close;
              return answer(true, "accepted", name + " accepted");
            },
            std::move(done));
      }
    }
    reply(answer(false, "invalid", name + ": unknown action"));
  }

  // --- messages, on the loop ---------------------------------------------------------------------

  void on_state(const mavros_msgs::State& m, TimeUs at) {
    ++messages_in_;
    state_us_ = at;
    if (m.connected != fcu_connected_)
      emit_event({LinkEvent::Kind::autopilot_text,
                  m.connected ? mavlink::kSeverityInfo : mavlink::kSeverityError,
                  m.connected ? "ros: MAVROS hears the autopilot" : "ros: MAVROS lost the autopilot"});
    fcu_connected_ = m.connected;
    if (!m.armed && last_.armed && phase_ != "ground") {
      phase_ = "ground";  // disarmed in the air or after a landing the console did not see
      takeoff_state_ = "none";
    }
    last_.armed = m.armed;
    last_.mode = m.mode;
  }

  void on_extended(const mavros_msgs::ExtendedState& m, TimeUs) {
    ++messages_in_;
    switch (m.landed_state) {
      case mavros_msgs::ExtendedState::LANDED_STATE_ON_GROUND:
        last_.landed = LandedState::on_ground;
        break;
      case mavros_msgs::ExtendedState::LANDED_STATE_IN_AIR:
        last_.landed = LandedState::in_air;
        break;
      case mavros_msgs::ExtendedState::LANDED_STATE_TAKEOFF:
        last_.landed = LandedState::taking_off;
        break;
      case mavros_msgs::ExtendedState::LANDED_STATE_LANDING:
        last_.landed = LandedState::landing;
        break;
      default:
        last_.landed = LandedState::unknown;
    }
  }

  void on_pose(const geometry_msgs::PoseStamped& m, TimeUs at) {
    const auto& p = m.pose.position;
    const auto& o = m.pose.orientation;
    const Quat q{o.w, o.x, o.y, o.z};
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !finite(q)) {
      ++errors_in_;
      return;
    }
    ++messages_in_;
    pose_us_ = at;
    z_enu_ = p.z;
    last_.now_us = at;
    last_.pos_ned_m = enu_to_ned({p.x, p.y, p.z});
    const Euler e = ned_attitude_of_enu(q);
    last_.roll_rad = e.roll_rad;
    last_.pitch_rad = e.pitch_rad;
    last_.yaw_rad = e.yaw_rad;
    if (last_.link_ok && on_telemetry_) on_telemetry_(last_);
  }

  void on_velocity(const geometry_msgs::TwistStamped& m, TimeUs) {
    const auto& v = m.twist.linear;  // velocity_local: world ENU
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
      ++errors_in_;
      return;
    }
    ++messages_in_;
    last_.vel_ned_m_s = enu_to_ned({v.x, v.y, v.z});
  }

  void on_battery(const sensor_msgs::BatteryState& m, TimeUs) {
    ++messages_in_;
    last_.battery_v = m.voltage;
    last_.battery_pct = std::isfinite(m.percentage) ? m.percentage * 100.0 : m.percentage;
  }

  std::unique_ptr<ServiceThread> services_;

  // ROS objects, as cmd_vel_: made and dropped on the worker, used from the service thread.
  std::vector<ros::Subscriber> subs_;
  ros::ServiceClient arming_, set_mode_, takeoff_, land_, command_;

  // Loop state.
  TimeUs state_us_ = 0, pose_us_ = 0;
  bool fcu_connected_ = false;
  double z_enu_ = 0.0;
};

}  // namespace

std::unique_ptr<UavLink> make_mavros_link(asio::io_context& io, const RosOptions& options) {
  return std::make_unique<MavrosLink>(io, options);
}

}  // namespace g2u::uav::roslink
