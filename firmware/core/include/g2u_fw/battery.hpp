// Battery reading hook: the board provides a function that returns the cell voltage; the core
// samples it at a slow rate and smooths it. No hook (or a failing one) -> bat_v omitted.
#pragma once

#include <cstdint>

namespace g2u::fw {

/// Board hook: returns the battery voltage in V, or a negative/non-finite value when unavailable.
/// Called from the sampling context at most once per BatteryMonitor::Params::period_us.
using BatteryReadFn = double (*)(void* ctx);

struct BatteryHook {
  BatteryReadFn read = nullptr;  ///< nullptr: no battery sensing on this board
  void* ctx = nullptr;           ///< passed to read
};

class BatteryMonitor {
 public:
  struct Params {
    std::uint32_t period_us = 1000000;  ///< read interval, us; default 1 s
    double smoothing = 0.3;             ///< exponential smoothing weight of a new reading, (0, 1]
  };
  struct State {
    bool have = false;    ///< a valid reading exists
    bool tried = false;   ///< the hook was called at least once
    double bat_v = -1.0;  ///< smoothed voltage, V (negative = unknown)
    std::uint64_t last_read_us = 0;
  };

  BatteryMonitor() : BatteryMonitor(Params{}) {}
  explicit BatteryMonitor(const Params& p) : params_(p) {}
  void set_hook(BatteryHook h) { hook_ = h; }

  /// Reads through the hook when due; returns the current voltage (negative when unknown).
  double update(std::uint64_t now_us);

  const State& state() const { return state_; }
  void reset() { state_ = State{}; }

 private:
  Params params_;
  BatteryHook hook_{};
  State state_{};
};

}  // namespace g2u::fw
