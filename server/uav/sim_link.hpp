// The built-in simulator as a UAV link: the multicopter model stepped on the console's loop.
#pragma once

#include <functional>
#include <vector>

#include <asio/io_context.hpp>
#include <asio/steady_timer.hpp>

#include "uav/sim/multicopter.hpp"
#include "uav/uav_link.hpp"

namespace g2u::uav {

class SimLink final : public UavLink {
 public:
  using SimEventHandler = std::function<void(const sim::SimEvent&)>;

  /// telemetry_rate_hz: how often the model is stepped and telemetry reported (default 50 Hz).
  SimLink(asio::io_context& io, sim::MulticopterParams params, sim::World world,
          double telemetry_rate_hz = 50.0);

  std::string kind() const override { return "sim"; }
  void start(TelemetryHandler on_telemetry) override;
  void stop() override;
  void set_setpoint(const FlightCommand& cmd, TimeUs now_us) override;
  void request(Action action, double param, ActionDone done) override;
  Telemetry telemetry() const override;
  LinkHealth health() const override;
  VehicleStatus vehicle_status() const override;

  /// Collisions, gates, grasps and battery warnings from the model.
  void on_event(SimEventHandler handler) { on_event_ = std::move(handler); }
  const sim::World& world() const { return model_.world(); }

 private:
  void tick();
  void follow_phase();

  asio::steady_timer timer_;
  sim::Multicopter model_;
  std::chrono::microseconds period_;
  std::chrono::steady_clock::time_point next_;
  std::chrono::steady_clock::time_point last_step_;
  TelemetryHandler on_telemetry_;
  SimEventHandler on_event_;
  Telemetry last_;
  sim::Phase last_phase_ = sim::Phase::on_ground;
  double takeoff_target_m_ = 0.0;
  std::string takeoff_state_ = "none";
  std::uint64_t setpoints_ = 0;
  std::uint64_t telemetry_sent_ = 0;
  std::uint64_t denied_ = 0;
  // Setpoint rate over the last second.
  std::vector<TimeUs> recent_setpoints_us_;
  bool running_ = false;
};

}  // namespace g2u::uav
