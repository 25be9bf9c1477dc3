// --ros-publish: the glove, the hand's attitude, gestures, the haptic level and the command sent
// to the UAV as ROS topics (docs/ros.md "--ros-publish"), whatever the UAV link. No ROS header here.
//
// The engine calls these on its loop after the setpoint went out; each call copies what it needs
// into a bounded queue and returns (no ROS call, no wait on ROS): a thread of this publisher builds
// and publishes the messages. A queue that backs up drops its oldest entries (counted).
#pragma once

#include <cstdint>
#include <memory>

#include "g2u/gestures.hpp"
#include "g2u/types.hpp"
#include "uav/ros/ros_link.hpp"

namespace g2u::rospub {

class GlovePublisher {
 public:
  virtual ~GlovePublisher() = default;
  /// Loop thread: a frame through the pipeline (Pipeline::FrameOutput's pose, calibrated wrist
  /// sample and gestures), received at console time receive_us.
  virtual void frame(const HandPose& pose, const ImuSample& wrist, const GestureEvents& gestures,
                     TimeUs receive_us) = 0;
  /// Loop thread: the command just given to the UAV link (as sent: zero unless motion_enabled).
  virtual void command(const FlightCommand& sent, TimeUs now_us) = 0;
  /// Loop thread: a haptic cue just sent to the glove.
  virtual void haptic(const HapticCue& cue, TimeUs now_us) = 0;
};

/// The publisher, joined to the ROS master of `options` (the same node as a ros:... UAV link).
/// Throws std::runtime_error when this g2u was built without ROS.
std::unique_ptr<GlovePublisher> make_glove_publisher(const uav::roslink::RosOptions& options);

}  // namespace g2u::rospub
