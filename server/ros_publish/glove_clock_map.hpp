// The glove's clock (GloveFrame::t_us, its own microseconds since boot) mapped onto ROS time: pure.
//
// stamp = t_glove + offset, where offset follows the smallest (receive time - glove time) seen: the
// frame that arrived fastest shows the clocks' true offset best (a delayed frame only ever adds
// to receive - glove), so network jitter does not move the stamps. The offset may creep up by
// `drift_ppm` of the glove time elapsed, so a glove clock slower than the console's is followed;
// a faster one lowers the minimum by itself. A glove clock that goes back (a reboot) or jumps by
// more than `jump_us` against the receive times starts the mapping again. Stamps never exceed the
// receive time and strictly increase. docs/ros.md "Stamps".
#pragma once

#include <algorithm>
#include <cstdint>

namespace g2u::rospub {

class GloveClockMap {
 public:
  struct Params {
    double drift_ppm = 200.0;          ///< the offset's largest rise per glove second, ppm (default 200)
    std::int64_t jump_us = 1'000'000;  ///< glove vs receive interval mismatch that re-anchors (default 1 s)
  };

  GloveClockMap() = default;
  explicit GloveClockMap(const Params& p) : params_(p) {}

  /// The ROS time (ns) of a frame with glove time `t_glove_us` received at ROS time `receive_ns`.
  std::int64_t map(std::uint64_t t_glove_us, std::int64_t receive_ns) {
    const std::int64_t t_ns = static_cast<std::int64_t>(t_glove_us) * 1000;
    const std::int64_t candidate = receive_ns - t_ns;
    bool anchor = !anchored_ || t_glove_us < last_glove_us_;
    if (!anchor) {
      const std::int64_t glove_dt_ns = t_ns - last_t_ns_;
      const std::int64_t receive_dt_ns = receive_ns - last_receive_ns_;
      anchor = glove_dt_ns - receive_dt_ns > params_.jump_us * 1000 ||
               receive_dt_ns - glove_dt_ns > params_.jump_us * 1000;
      if (!anchor) {
        const auto creep =
            static_cast<std::int64_t>(static_cast<double>(glove_dt_ns) * params_.drift_ppm * 1e-6);
        offset_ns_ = std::min(offset_ns_ + creep, candidate);
      }
    }
    if (anchor) {
      offset_ns_ = candidate;
      ++anchors_;
    }
    anchored_ = true;
    std::int64_t stamp = t_ns + offset_ns_;
    // A lower offset can map a frame before the previous one: keep the order (last < receive).
    if (stamp <= last_stamp_ns_) stamp = last_stamp_ns_ + 1;
    last_glove_us_ = t_glove_us;
    last_t_ns_ = t_ns;
    last_receive_ns_ = receive_ns;
    last_stamp_ns_ = stamp;
    return stamp;
  }

  /// Times the mapping (re)started: 1 after the first frame, +1 per reboot or clock jump.
  std::uint64_t anchors() const { return anchors_; }
  /// ROS time minus glove time, ns: the current offset.
  std::int64_t offset_ns() const { return offset_ns_; }

 private:
  Params params_;
  bool anchored_ = false;
  std::uint64_t anchors_ = 0;
  std::uint64_t last_glove_us_ = 0;
  std::int64_t last_t_ns_ = 0, last_receive_ns_ = 0, last_stamp_ns_ = 0;
  std::int64_t offset_ns_ = 0;
};

}  // namespace g2u::rospub
