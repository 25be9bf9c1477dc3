// Deterministic wind for the simulator: a constant mean plus gusts driven by a seeded SplitMix64 PRNG.
#pragma once

#include <cstdint>

#include "g2u/math.hpp"

namespace g2u::sim {

/// SplitMix64 (Steele, Lea, Flood 2014): a tiny, fast, fully specified PRNG. Our own so that a seed
/// gives the same sequence on every compiler and standard library (std distributions do not).
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed = 0) : state_(seed) {}
  std::uint64_t next_u64();
  /// Uniform in [-1, 1), 53 bits of resolution.
  double next_symmetric();
  std::uint64_t state() const { return state_; }
  void set_state(std::uint64_t s) { state_ = s; }

 private:
  std::uint64_t state_;
};

/// Wind parameters. The mean wind is given the meteorological way (where it comes FROM).
struct WindParams {
  double speed_m_s = 0.0;   ///< mean horizontal wind speed, m/s, >= 0. Default 0 (calm).
  double from_deg = 0.0;    ///< direction the wind blows from, deg clockwise from north. Default 0.
  double gust_m_s = 0.0;    ///< standard deviation of the gust per horizontal axis, m/s. Default 0.
  double gust_tau_s = 2.0;  ///< correlation time of the gusts, s, > 0. Default 2 s.
  std::uint64_t seed = 1;   ///< PRNG seed for the gusts. Default 1.
};

/// Evolving wind state: the gust component per horizontal axis and the PRNG.
struct WindState {
  Vec3 gust_ned_m_s;            ///< current gust, NED m/s (z always 0)
  std::uint64_t rng_state = 1;  ///< SplitMix64 state
};

/// Mean + first-order (Ornstein-Uhlenbeck) gusts, stepped with a fixed dt.
class Wind {
 public:
  explicit Wind(const WindParams& p = {});
  /// Advances the gusts by dt_s (> 0) and returns the wind velocity (air motion) in NED m/s.
  Vec3 step(double dt_s);
  /// Wind velocity now, NED m/s (the air moves this way), z = 0.
  Vec3 velocity_ned_m_s() const;
  const WindParams& params() const { return p_; }
  const WindState& state() const { return s_; }
  void set_state(const WindState& s) { s_ = s; }
  void reset();

 private:
  WindParams p_;
  WindState s_;
  Vec3 mean_ned_m_s_;
  double cached_dt_s_ = -1.0;  // the OU coefficients for the last dt (the model uses one dt)
  double cached_a_ = 0.0, cached_k_ = 0.0;
};

}  // namespace g2u::sim
