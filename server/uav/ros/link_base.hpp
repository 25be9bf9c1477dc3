// What the ROS profiles (ros:driver, ros:mavros; docs/ros.md) share: the loop's 20 Hz tick, the
// velocity stream on a Twist topic, the master's state, the type check of the topics, the
// take-off phases, and the health counters.
//
// Threads, as RosClient says: connect()/disconnect()/topics() run on the node's worker, message
// callbacks on its spinner, and everything else on the console's loop. The worker's ROS objects
// are guarded by ros_mutex_, which the loop only ever try-locks (it never waits for the worker).
#pragma once

#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <ros/publisher.h>
#include <asio/io_context.hpp>
#include <asio/steady_timer.hpp>

#include "uav/ros/ros_node.hpp"

namespace g2u::uav::roslink {

inline ActionResult answer(bool ok, const std::string& code, const std::string& message) {
  return {ok, code, message};
}

class RosLinkBase : public UavLink, public RosClient {
 public:
  /// `profile` names the link in its health ("ROS driver: ..."); a take-off that has not climbed
  /// kAirborne_m within `takeoff_climb_us` of `takeoff_from` (words for the log) has failed.
  RosLinkBase(asio::io_context& io, RosOptions options, std::string profile, TimeUs takeoff_climb_us,
              std::string takeoff_from);

  std::string kind() const override { return "ros"; }
  /// Joins the process's ROS node and starts the tick. A derived start() sets its own state first.
  void start(TelemetryHandler on_telemetry) override;
  /// Leaves the node (returns once the worker no longer uses this link) and stops the tick. A
  /// derived destructor must call stop(): the worker may be calling into the derived part.
  void stop() override;
  void set_setpoint(const FlightCommand& cmd, TimeUs now_us) override;
  Telemetry telemetry() const override { return last_; }
  /// The shared counters and detail; `specifics` (the profile's own notes) follows the names.
  LinkHealth health_with(const std::string& specifics) const;

  // RosClient, worker thread.
  void topics(const std::vector<ros::master::TopicInfo>& published) override;
  void master_state(bool up, const std::string& detail) override;

 protected:
  static constexpr double kAirborne_m = 0.3;    ///< height above the take-off point that is airborne
  static constexpr double kSettled_m_s = 0.15;  ///< vertical speed of a finished climb or touchdown

  /// Loop, every 50 ms while running.
  virtual void tick(TimeUs now) = 0;
  /// Loop: records whether the vehicle is reachable, logging each change (`up` or `lost`); while it
  /// is not, the tick's telemetry carries the lost link (the engine's alarm and haptic cue). True
  /// when the link is up.
  bool follow_link(bool ok, TimeUs now, const std::string& up, const std::string& lost);
  /// Loop: the setpoint on cmd_vel_ as a body-FLU Twist, zero unless `may_move`, motion is enabled
  /// and the setpoint is finite and fresh (last-resort clamps as the MAVLink link's).
  void publish_velocity(TimeUs now, bool may_move);
  /// Loop: the take-off phases from the height above the take-off point.
  void follow_takeoff(double height_m, TimeUs now);
  /// Worker, at the end of connect(): the topic names for the health detail; counts a (re)join.
  void joined(std::string names);

  asio::io_context& io_;
  RosOptions options_;
  TelemetryHandler on_telemetry_;
  bool running_ = false;

  // ROS objects: made and dropped on the worker, published to from the loop.
  std::mutex ros_mutex_;
  ros::Publisher cmd_vel_;
  std::map<std::string, std::string> expected_;  ///< the worker's: topic -> type (set in connect())

  // Loop state.
  bool master_up_ = false;
  Telemetry last_;
  double ground_z_ = 0.0;  ///< ENU height of the take-off point
  std::string phase_ = "ground";
  std::string takeoff_state_ = "none";
  double takeoff_target_m_ = 0.0;
  TimeUs takeoff_us_ = 0;
  FlightCommand setpoint_;
  TimeUs setpoint_us_ = 0;
  std::uint64_t messages_in_ = 0, messages_out_ = 0, errors_in_ = 0;

 private:
  void schedule();

  asio::steady_timer timer_;
  std::shared_ptr<RosNode> node_;
  std::string profile_;
  TimeUs takeoff_climb_us_;
  std::string takeoff_from_;
  std::uint64_t setpoints_skipped_ = 0;  ///< loop: setpoints not sent while the worker held the mutex
  std::uint64_t reconnects_ = 0;
  std::string master_detail_ = "joining the ROS master";
  std::string names_, type_problem_;
  std::deque<TimeUs> sent_us_;
};

}  // namespace g2u::uav::roslink
