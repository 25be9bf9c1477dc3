// The console's one ROS node: ros::init once, a worker thread that joins the master, re-joins it
// after a roscore restart, and an AsyncSpinner that runs subscriber callbacks.
//
// Threads: the worker and the spinner are roscpp's side. Clients set up their publishers and
// subscribers in connect() on the worker thread; their callbacks run on the spinner thread and must
// only copy the message and post it to the console's loop. Publishing (ros::Publisher::publish) is
// thread-safe in roscpp and is done from the loop.
#pragma once

#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <ros/master.h>
#include <ros/node_handle.h>
#include <ros/spinner.h>

#include "uav/ros/ros_link.hpp"

namespace g2u::uav::roslink {

/// Something that lives in the ROS graph while the master is reachable.
class RosClient {
 public:
  virtual ~RosClient() = default;
  /// Worker thread: advertise and subscribe (the master is reachable).
  virtual void connect(ros::NodeHandle& nh) = 0;
  /// Worker thread: drop every publisher and subscriber (the master went away, or stop).
  virtual void disconnect() = 0;
  /// Worker thread, every poll while connected: the topics the master knows and their types.
  virtual void topics(const std::vector<ros::master::TopicInfo>& published) { (void)published; }
  /// Worker thread: the master became reachable (true) or not; `detail` says which and where.
  virtual void master_state(bool up, const std::string& detail) = 0;
};

class RosNode {
 public:
  /// The process's node, made on first use with these options (later options must agree on the
  /// master and namespace: a process is one ROS node). Throws std::runtime_error on a conflict.
  static std::shared_ptr<RosNode> instance(const RosOptions& options);
  ~RosNode();
  RosNode(const RosNode&) = delete;
  RosNode& operator=(const RosNode&) = delete;

  /// Adds a client; connect() is called on the worker once the master is up. Any thread.
  void add(RosClient* client);
  /// Removes it (disconnect() first if connected); returns once the worker no longer uses it.
  void remove(RosClient* client);
  const std::string& master_uri() const { return master_uri_; }

 private:
  explicit RosNode(const RosOptions& options);
  void run();
  void poll_once();

  std::string master_uri_;
  std::string ns_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<RosClient*> clients_;
  std::vector<RosClient*> connected_;  ///< clients whose connect() ran on the current master session
  std::unique_ptr<ros::NodeHandle> nh_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
  bool master_up_ = false;
  bool stopping_ = false;
  std::thread worker_;
};

}  // namespace g2u::uav::roslink
