// --ros-publish with roscpp: a queue filled on the console's loop, emptied by a publishing thread.
#include "ros_publish/glove_publisher.hpp"

#include <condition_variable>
#include <cstdio>
#include <deque>
#include <limits>
#include <mutex>
#include <thread>
#include <variant>

#include <geometry_msgs/QuaternionStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <geometry_msgs/Vector3Stamped.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>

#include "common/clock.hpp"
#include "g2u/math.hpp"
#include "ros_publish/glove_clock_map.hpp"
#include "uav/ros/ros_node.hpp"

namespace g2u::rospub {

namespace {

using uav::roslink::RosClient;
using uav::roslink::RosNode;
using uav::roslink::RosOptions;

constexpr std::size_t kQueueMax = 512;  // ~1 s of a 200 Hz glove with its commands; oldest dropped
constexpr const char* kHandFrame = "g2u_hand";
constexpr const char* kReferenceFrame = "g2u_reference";
constexpr const char* kBodyFrame = "g2u_uav_body";
// Nominal orientation variances (rad^2), not an estimate: roll/pitch 2 deg, yaw 5 deg with a
// magnetometer; without one the yaw is the gyro's integral (no absolute heading): 180 deg.
constexpr double kRollPitchVar = (2.0 * kDegToRad) * (2.0 * kDegToRad);
constexpr double kYawVarMag = (5.0 * kDegToRad) * (5.0 * kDegToRad);
constexpr double kYawVarNoMag = kPi * kPi;
constexpr std::array<const char*, kFingerCount> kFingerJoints = {"thumb_flex", "index_flex", "middle_flex",
                                                                 "ring_flex", "little_flex"};

double pattern_code(HapticPattern p) {
  switch (p) {
    case HapticPattern::off:
      return 0.0;
    case HapticPattern::pulse:
      return 1.0;
    case HapticPattern::continuous:
      return 2.0;
  }
  return 0.0;
}

ros::Time ros_time(std::int64_t ns) {
  ros::Time t;
  t.fromNSec(static_cast<std::uint64_t>(std::max<std::int64_t>(ns, 1)));
  return t;
}

struct FrameItem {
  HandPose pose;
  ImuSample wrist;
  GestureEvents gestures;
  TimeUs receive_us = 0;
};
struct CommandItem {
  FlightCommand sent;
  TimeUs at_us = 0;
};
struct HapticItem {
  HapticCue cue;
  TimeUs at_us = 0;
};
using Item = std::variant<FrameItem, CommandItem, HapticItem>;

class RosGlovePublisher final : public GlovePublisher, public RosClient {
 public:
  explicit RosGlovePublisher(const RosOptions& options) {
    node_ = RosNode::instance(options);  // std::runtime_error on a conflicting ROS setup
    thread_ = std::thread([this] { run(); });
    node_->add(this);
  }

  ~RosGlovePublisher() override {
    node_->remove(this);
    {
      std::lock_guard lock(queue_mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }

  // --- loop thread: copy, queue, return --------------------------------------------------------

  void frame(const HandPose& pose, const ImuSample& wrist, const GestureEvents& gestures,
             TimeUs receive_us) override {
    push(FrameItem{pose, wrist, gestures, receive_us});
  }
  void command(const FlightCommand& sent, TimeUs now_us) override { push(CommandItem{sent, now_us}); }
  void haptic(const HapticCue& cue, TimeUs now_us) override { push(HapticItem{cue, now_us}); }

  // --- RosClient: the node's worker thread -------------------------------------------------------

  void connect(ros::NodeHandle& nh) override {
    std::lock_guard lock(ros_mutex_);
    imu_ = nh.advertise<sensor_msgs::Imu>("g2u/imu", 50);
    fingers_ = nh.advertise<sensor_msgs::JointState>("g2u/fingers", 50);
    attitude_ = nh.advertise<geometry_msgs::Vector3Stamped>("g2u/attitude", 50);
    attitude_rel_ = nh.advertise<geometry_msgs::QuaternionStamped>("g2u/attitude_rel", 50);
    gesture_ = nh.advertise<sensor_msgs::JointState>("g2u/gesture", 20);
    haptic_ = nh.advertise<sensor_msgs::JointState>("g2u/haptic", 20);
    command_ = nh.advertise<geometry_msgs::TwistStamped>("g2u/command", 50);
    connected_ = true;
  }

  void disconnect() override {
    std::lock_guard lock(ros_mutex_);
    for (ros::Publisher* p : {&imu_, &fingers_, &attitude_, &attitude_rel_, &gesture_, &haptic_, &command_})
      p->shutdown();
    connected_ = false;
  }

  void master_state(bool up, const std::string& detail) override {
    if (up == master_up_) return;  // the worker is the only caller: no lock needed
    master_up_ = up;
    std::printf("g2u serve: --ros-publish: %s\n", up ? ("publishing on " + detail).c_str() : detail.c_str());
    std::fflush(stdout);
  }

 private:
  void push(Item item) {
    {
      std::lock_guard lock(queue_mutex_);
      if (queue_.size() >= kQueueMax) {
        queue_.pop_front();
        ++dropped_;
      }
      queue_.push_back(item);  // trivially copyable
    }
    wake_.notify_one();
  }

  void run() {
    std::unique_lock lock(queue_mutex_);
    while (true) {
      wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      const Item item = queue_.front();  // trivially copyable
      queue_.pop_front();
      lock.unlock();
      publish(item);
      lock.lock();
    }
  }

  /// Console time (monotonic) -> ROS time, through the current offset between the two clocks.
  static std::int64_t ros_ns_of(TimeUs console_us) {
    const std::int64_t now_ns = static_cast<std::int64_t>(ros::Time::now().toNSec());
    return now_ns - (monotonic_now_us() - console_us) * 1000;
  }

  void publish(const Item& item) {
    std::lock_guard lock(ros_mutex_);
    if (!connected_) return;
    if (const auto* f = std::get_if<FrameItem>(&item)) publish_frame(*f);
    if (const auto* c = std::get_if<CommandItem>(&item)) publish_command(*c);
    if (const auto* h = std::get_if<HapticItem>(&item)) publish_haptic(*h);
  }

  void publish_frame(const FrameItem& f) {
    const ros::Time stamp = ros_time(clock_.map(f.pose.t_us, ros_ns_of(f.receive_us)));
    const HandPose& p = f.pose;

    sensor_msgs::Imu imu;
    imu.header.stamp = stamp;
    imu.header.frame_id = kHandFrame;
    imu.orientation.w = p.wrist_q.w;
    imu.orientation.x = p.wrist_q.x;
    imu.orientation.y = p.wrist_q.y;
    imu.orientation.z = p.wrist_q.z;
    imu.orientation_covariance = {
        kRollPitchVar, 0, 0, 0, kRollPitchVar, 0, 0, 0, f.wrist.has_mag ? kYawVarMag : kYawVarNoMag};
    imu.angular_velocity.x = p.wrist_rate_deg_s.x * kDegToRad;
    imu.angular_velocity.y = p.wrist_rate_deg_s.y * kDegToRad;
    imu.angular_velocity.z = p.wrist_rate_deg_s.z * kDegToRad;
    imu.linear_acceleration.x = f.wrist.acc_g.x * kGravity_m_s2;
    imu.linear_acceleration.y = f.wrist.acc_g.y * kGravity_m_s2;
    imu.linear_acceleration.z = f.wrist.acc_g.z * kGravity_m_s2;
    imu_.publish(imu);  // rate and acceleration covariances: all zero ("unknown", sensor_msgs/Imu)

    sensor_msgs::JointState fingers;
    fingers.header.stamp = stamp;
    fingers.header.frame_id = kHandFrame;
    for (int i = 0; i < kFingerCount; ++i) {
      const FingerState& s = p.fingers[static_cast<std::size_t>(i)];
      constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
      fingers.name.emplace_back(kFingerJoints[static_cast<std::size_t>(i)]);
      fingers.position.push_back(s.present ? s.flex_deg * kDegToRad : kNaN);
      fingers.velocity.push_back(s.present ? s.flex_rate_deg_s * kDegToRad : kNaN);
    }
    fingers_.publish(fingers);

    geometry_msgs::Vector3Stamped att;
    att.header.stamp = stamp;
    att.header.frame_id = kReferenceFrame;
    att.vector.x = p.tilt_forward_deg;
    att.vector.y = p.tilt_right_deg;
    att.vector.z = p.yaw_left_deg;
    attitude_.publish(att);

    geometry_msgs::QuaternionStamped rel;
    rel.header = att.header;
    rel.quaternion.w = p.wrist_rel_q.w;
    rel.quaternion.x = p.wrist_rel_q.x;
    rel.quaternion.y = p.wrist_rel_q.y;
    rel.quaternion.z = p.wrist_rel_q.z;
    attitude_rel_.publish(rel);

    for (const GestureEvent& g : f.gestures) {
      sensor_msgs::JointState e;
      // The event's own glove time, mapped as the frame's (events come with the frame they end).
      e.header.stamp = g.t_us == p.t_us ? stamp : ros_time(clock_.map(g.t_us, ros_ns_of(f.receive_us)));
      e.header.frame_id = kHandFrame;
      e.name.emplace_back(to_string(g.kind));
      e.position.push_back(1.0);
      gesture_.publish(e);
    }
  }

  void publish_command(const CommandItem& c) {
    geometry_msgs::TwistStamped t;
    t.header.stamp = ros_time(ros_ns_of(c.at_us));
    t.header.frame_id = kBodyFrame;
    const FlightCommand& s = c.sent;
    if (s.motion_enabled) {  // as every link sends it: zero velocity unless motion is enabled
      t.twist.linear.x = s.forward_m_s;
      t.twist.linear.y = -s.right_m_s;
      t.twist.linear.z = -s.down_m_s;
      t.twist.angular.z = -s.yaw_rate_deg_s * kDegToRad;
    }
    command_.publish(t);
  }

  void publish_haptic(const HapticItem& h) {
    sensor_msgs::JointState j;
    j.header.stamp = ros_time(ros_ns_of(h.at_us));
    j.name = {"level", "intensity", "pattern"};
    j.position = {static_cast<double>(h.cue.level), h.cue.intensity, pattern_code(h.cue.pattern)};
    haptic_.publish(j);
  }

  std::shared_ptr<RosNode> node_;
  std::thread thread_;

  std::mutex queue_mutex_;
  std::condition_variable wake_;
  std::deque<Item> queue_;
  bool stopping_ = false;
  std::uint64_t dropped_ = 0;

  // The publishing thread's (and connect/disconnect's, on the node's worker).
  std::mutex ros_mutex_;
  bool connected_ = false;
  ros::Publisher imu_, fingers_, attitude_, attitude_rel_, gesture_, haptic_, command_;
  GloveClockMap clock_;     // the publishing thread's only
  bool master_up_ = false;  // the worker's only
};

}  // namespace

std::unique_ptr<GlovePublisher> make_glove_publisher(const RosOptions& options) {
  return std::make_unique<RosGlovePublisher>(options);
}

}  // namespace g2u::rospub
