// The console's one ROS node: init once, join and re-join the master on a worker thread.
#include "uav/ros/ros_node.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

#include <ros/init.h>
#include <ros/this_node.h>

namespace g2u::uav::roslink {

namespace {

constexpr auto kPollPeriod = std::chrono::milliseconds(500);

std::mutex g_instance_mutex;
std::weak_ptr<RosNode> g_instance;
std::string g_master, g_ns;  // what the process's ros::init was given (ros::init runs once)
bool g_initialised = false;

std::string resolve_master(const RosOptions& o) {
  if (!o.master_uri.empty()) return o.master_uri;
  if (const char* env = std::getenv("ROS_MASTER_URI"); env && *env) return env;
  return "http://localhost:11311";
}

}  // namespace

std::shared_ptr<RosNode> RosNode::instance(const RosOptions& options) {
  std::lock_guard lock(g_instance_mutex);
  if (auto node = g_instance.lock()) {
    if (resolve_master(options) != node->master_uri_ || (!options.ns.empty() && options.ns != node->ns_))
      throw std::runtime_error("ros: one node per process: master and namespace must agree");
    return node;
  }
  std::shared_ptr<RosNode> node(new RosNode(options));
  g_instance = node;
  return node;
}

RosNode::RosNode(const RosOptions& options) : master_uri_(resolve_master(options)), ns_(options.ns) {
  if (!g_initialised) {
    ros::M_string remap = options.remap;
    remap["__master"] = master_uri_;
    if (!ns_.empty()) remap["__ns"] = ns_;
    // No SIGINT handler (the console owns its signals) and no rosout: its publisher would wait
    // for the master inside ros::start, and the console logs on stdout.
    ros::init(remap, options.node_name, ros::init_options::NoSigintHandler | ros::init_options::NoRosout);
    g_initialised = true;
    g_master = master_uri_;
    g_ns = ns_;
  } else if (g_master != master_uri_ || g_ns != ns_) {
    throw std::runtime_error("ros: ros::init already ran with master " + g_master + " namespace '" + g_ns +
                             "'");
  }
  // Calls that wait for the master give up after 1 s, so the worker never hangs on a dead master.
  ros::master::setRetryTimeout(ros::WallDuration(1.0));
  ros::start();
  spinner_ = std::make_unique<ros::AsyncSpinner>(1);
  spinner_->start();
  worker_ = std::thread([this] { run(); });
}

RosNode::~RosNode() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
  spinner_->stop();
  ros::shutdown();
}

void RosNode::add(RosClient* client) {
  {
    std::lock_guard lock(mutex_);
    clients_.push_back(client);
  }
  wake_.notify_all();
}

void RosNode::remove(RosClient* client) {
  std::lock_guard lock(mutex_);
  clients_.erase(std::remove(clients_.begin(), clients_.end(), client), clients_.end());
  const auto c = std::find(connected_.begin(), connected_.end(), client);
  if (c == connected_.end()) return;
  connected_.erase(c);
  client->disconnect();
}

void RosNode::run() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    lock.unlock();
    poll_once();
    lock.lock();
    wake_.wait_for(lock, kPollPeriod, [this] { return stopping_; });
  }
  for (RosClient* c : connected_) c->disconnect();
  connected_.clear();
  nh_.reset();
}

void RosNode::poll_once() {
  // Outside the lock: the XML-RPC call to the master can take up to the retry timeout.
  const bool up = ros::master::check();
  std::vector<ros::master::TopicInfo> topics;
  if (up) ros::master::getTopics(topics);
  std::lock_guard lock(mutex_);
  if (!up && master_up_) {
    // A roscore restart forgets every registration: drop ours now, register again when it is back.
    for (RosClient* c : connected_) c->disconnect();
    connected_.clear();
    nh_.reset();
  }
  master_up_ = up;
  if (!up) {
    // Every poll: a client added meanwhile hears it too (the loop side keeps only changes).
    for (RosClient* c : clients_)
      c->master_state(false, "no ROS master at " + master_uri_ + " (start roscore, or --ros-master URI)");
    return;
  }
  if (!nh_) nh_ = std::make_unique<ros::NodeHandle>();
  for (RosClient* c : clients_) {
    if (std::find(connected_.begin(), connected_.end(), c) == connected_.end()) {
      c->connect(*nh_);
      connected_.push_back(c);
    }
    c->master_state(true, "ROS master " + master_uri_ + ", node " + ros::this_node::getName());
  }
  for (RosClient* c : connected_) c->topics(topics);
}

}  // namespace g2u::uav::roslink
