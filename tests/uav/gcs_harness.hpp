// A scripted vehicle around one GcsProtocol, with explicit time (shared by the GcsProtocol tests).
#pragma once

#include <gtest/gtest.h>

#include <vector>

#include "uav/mavlink/gcs_protocol.hpp"

namespace g2u::mavlink::gcs_test {

constexpr TimeUs kMs = 1000;
constexpr TimeUs kS = 1'000'000;

// A scripted vehicle (sysid 1, compid 1) around one GcsProtocol; records everything it sends.
struct Harness {
  explicit Harness(GcsParams p = {}) : gcs(std::move(p)) {}

  GcsProtocol gcs;
  Encoder vehicle{1, 1};
  TimeUs t = 0;
  struct Sent {
    TimeUs t_us;
    Message msg;
  };
  std::vector<Sent> sent;
  std::vector<CommandResult> results;
  std::vector<std::pair<TimeUs, GcsEvent>> events;
  std::vector<AutopilotText> texts;
  std::vector<FlowEvent> flow;

  template <class M>
  void vehicle_sends(const M& m) {
    gcs.on_datagram(vehicle.encode(m), t);
  }

  void heartbeat(std::uint8_t autopilot, std::uint32_t custom_mode, bool armed = false) {
    Heartbeat hb;
    hb.type = kMavTypeQuadrotor;
    hb.autopilot = autopilot;
    hb.base_mode = static_cast<std::uint8_t>(kModeFlagCustomModeEnabled | (armed ? kModeFlagSafetyArmed : 0));
    hb.custom_mode = custom_mode;
    hb.system_status = kStateStandby;
    vehicle_sends(hb);
  }

  void ack(std::uint16_t command, std::uint8_t result) {
    CommandAck a;
    a.command = command;
    a.result = result;
    a.target_system = 255;
    a.target_component = 190;
    vehicle_sends(a);
  }

  void poll() {
    GcsOutput out = gcs.poll(t);
    Parser p;
    for (const auto& bytes : out.frames) {
      const auto frames = p.feed(bytes);
      ASSERT_EQ(frames.size(), 1u);
      EXPECT_EQ(frames[0].sysid, 255);
      EXPECT_EQ(frames[0].compid, 190);
      sent.push_back({t, *decode(frames[0])});
    }
    results.insert(results.end(), out.results.begin(), out.results.end());
    for (const auto e : out.events) events.emplace_back(t, e);
    texts.insert(texts.end(), out.texts.begin(), out.texts.end());
    flow.insert(flow.end(), out.flow.begin(), out.flow.end());
  }

  template <class M>
  std::vector<std::pair<TimeUs, M>> sent_of() const {
    std::vector<std::pair<TimeUs, M>> v;
    for (const auto& s : sent) {
      if (const auto* m = std::get_if<M>(&s.msg)) v.emplace_back(s.t_us, *m);
    }
    return v;
  }
  std::vector<std::pair<TimeUs, CommandLong>> commands(std::uint16_t id) const {
    std::vector<std::pair<TimeUs, CommandLong>> v;
    for (const auto& [ts, c] : sent_of<CommandLong>()) {
      if (c.command == id) v.emplace_back(ts, c);
    }
    return v;
  }
  int event_count(GcsEvent e) const {
    int n = 0;
    for (const auto& [ts, x] : events) n += (x == e);
    return n;
  }
  // Advances to `end` in steps of dt, polling each step; `each` runs before every poll.
  template <class F>
  void run_until(TimeUs end, TimeUs dt, F&& each) {
    while (t + dt <= end) {
      t += dt;
      each();
      poll();
    }
  }
  void run_until(TimeUs end, TimeUs dt) {
    run_until(end, dt, [] {});
  }
};

inline FlightCommand velocity(double fwd, double right, double down, double yaw_deg_s) {
  FlightCommand c;
  c.forward_m_s = fwd;
  c.right_m_s = right;
  c.down_m_s = down;
  c.yaw_rate_deg_s = yaw_deg_s;
  c.motion_enabled = true;
  return c;
}

}  // namespace g2u::mavlink::gcs_test
