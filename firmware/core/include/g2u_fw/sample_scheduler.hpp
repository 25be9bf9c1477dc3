// Fixed-rate sampling scheduler: deadlines computed from the start tick (drift-free), late ticks
// skipped rather than bursted. Time comes in as a microsecond tick from the board.
#pragma once

#include <cstdint>

namespace g2u::fw {

class SampleScheduler {
 public:
  struct Params {
    double rate_hz = 200.0;  ///< sampling rate, Hz, (0, 2000]; default 200
    std::uint32_t max_late =
        2;  ///< more than this many periods late: skip to the newest due sample (count missed)
  };
  struct State {
    bool started = false;
    std::uint64_t start_us = 0;  ///< tick of sample 0
    std::uint64_t next_k = 0;    ///< index of the next sample
    std::uint64_t missed = 0;    ///< samples skipped because the board was late
  };
  /// The outcome of a poll.
  struct Tick {
    bool due = false;               ///< take a sample now
    std::uint64_t k = 0;            ///< its index (0-based since start)
    std::uint64_t deadline_us = 0;  ///< its scheduled tick (use as the frame's t_us for regular stamps)
    std::uint32_t skipped = 0;      ///< samples skipped before this one
  };

  SampleScheduler() : SampleScheduler(Params{}) {}
  explicit SampleScheduler(const Params& p);

  /// Sets sample 0 at now_us.
  void start(std::uint64_t now_us);
  /// Scheduled tick of sample k: start + round(k * 1e6 / rate). Never accumulates rounding.
  std::uint64_t deadline_us(std::uint64_t k) const;
  std::uint64_t next_deadline_us() const { return deadline_us(state_.next_k); }
  /// Call often (or sleep until next_deadline_us()); returns due once per sample. Starts on the
  /// first call if start() was not called.
  Tick poll(std::uint64_t now_us);

  const Params& params() const { return params_; }
  const State& state() const { return state_; }
  void set_state(const State& s) { state_ = s; }
  void reset() { state_ = State{}; }

 private:
  Params params_;
  State state_{};
};

}  // namespace g2u::fw
