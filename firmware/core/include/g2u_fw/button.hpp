// Debounced push button (the Reset-pose button, frame btn bit 0): the reported state changes only
// after the raw input has held its new level for debounce_us.
#pragma once

#include <cstdint>

namespace g2u::fw {

class Debouncer {
 public:
  struct Params {
    std::uint32_t debounce_us = 20000;  ///< time the raw level must hold, us; default 20 ms
  };
  struct State {
    bool stable = false;         ///< debounced level (true = pressed)
    bool candidate = false;      ///< last raw level seen
    std::uint64_t since_us = 0;  ///< when the raw level became `candidate`
    bool started = false;
  };

  Debouncer() : Debouncer(Params{}) {}
  explicit Debouncer(const Params& p) : params_(p) {}

  /// Feeds the raw level at now_us; returns the debounced level.
  bool update(bool raw_pressed, std::uint64_t now_us);
  bool pressed() const { return state_.stable; }

  const State& state() const { return state_; }
  void set_state(const State& s) { state_ = s; }
  void reset() { state_ = State{}; }

 private:
  Params params_;
  State state_{};
};

}  // namespace g2u::fw
