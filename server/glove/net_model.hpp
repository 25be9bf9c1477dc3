// Network impairments between the glove and the console, without sockets or clocks: frame k sent at
// glove time t_us -> zero or more datagrams, each with its delivery time on the same clock.
// Deterministic from the seed. The virtual glove puts it on a real UDP socket; simulations
// (tests/bench/wifi_gap_harness.cpp) feed the delivery times straight to the pipeline.
//
// Models (docs/virtual-glove.md "Network impairments"):
// - i.i.d. loss, duplication, reordering (hold one frame back behind the next), uniform jitter;
// - bursty loss: a Gilbert-Elliott two-state Markov chain stepped once per frame, every frame lost
//   in the bad state; mean burst length burst_ms and mean time between burst starts burst_every_s;
// - the `wifi` jitter profile: a FIFO radio link with a small per-datagram latency and holds
//   (Poisson): while a hold lasts nothing leaves, at its end the queued frames leave together
//   (bunching). Short holds model contention and retries, spikes (50-150 ms) scans and AP buffering.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "glove/det_rng.hpp"

namespace g2u::glove {

enum class JitterProfile : std::uint8_t { none, wifi };

/// The `wifi` jitter profile's constants (documented in docs/virtual-glove.md; tests and benches
/// may change them through Impairments::wifi).
struct WifiJitter {
  double base_min_ms = 1.0;  ///< per-datagram latency, uniform [base_min_ms, base_max_ms], ms
  double base_max_ms = 4.0;
  double short_hold_rate_hz = 1.0;  ///< short holds (contention, retries): Poisson rate, 1/s
  double short_hold_min_ms = 10.0;  ///< their length, uniform [min, max], ms
  double short_hold_max_ms = 45.0;
  double spike_rate_hz = 0.2;  ///< delay spikes (background scans, AP buffering): Poisson rate, 1/s
  double spike_min_ms = 50.0;  ///< their length, uniform [min, max], ms
  double spike_max_ms = 150.0;
  double release_gap_ms = 0.1;  ///< FIFO spacing of datagrams that leave together, ms
};

/// Network impairments applied to the outgoing frames (deterministic from the seed).
struct Impairments {
  double loss =
      0.0;  ///< probability a frame is dropped, [0, 1) (i.i.d.; in the good state of the burst model)
  double duplicate = 0.0;      ///< probability a frame is sent twice, [0, 1]
  double reorder = 0.0;        ///< probability a frame is held back and sent after the next one, [0, 1]
  double jitter_ms = 0.0;      ///< extra send delay, uniform in [0, jitter_ms], ms (may reorder)
  double burst_ms = 0.0;       ///< Gilbert-Elliott loss bursts: mean burst length, ms; 0 = off
  double burst_every_s = 0.0;  ///< mean time from the start of one burst to the start of the next, s
  JitterProfile jitter_profile = JitterProfile::none;
  WifiJitter wifi{};
};

/// "" when p can be used at rate_hz, otherwise why not, naming the glove-sim option.
std::string validate(const Impairments& p, double rate_hz);
const char* to_string(JitterProfile j);

/// One datagram on its way: the frame's bytes, its sample index and its delivery time (glove clock).
struct Datagram {
  std::string bytes;
  std::uint64_t k = 0;
  std::uint64_t at_us = 0;
  bool duplicate = false;  ///< the second copy of a duplicated frame
};

struct NetStats {
  std::uint64_t lost = 0;        ///< frames dropped (i.i.d. and bursts)
  std::uint64_t burst_lost = 0;  ///< of which in a loss burst
  std::uint64_t bursts = 0;      ///< loss bursts begun
  std::uint64_t duplicated = 0;
  std::uint64_t reordered = 0;
  std::uint64_t short_holds = 0;  ///< wifi profile: short holds begun
  std::uint64_t spikes = 0;       ///< wifi profile: delay spikes begun
  std::uint64_t held = 0;         ///< wifi profile: datagrams that waited for a hold to end
};

class NetworkModel {
 public:
  /// Throws std::invalid_argument with validate()'s message.
  NetworkModel(const Impairments& p, double rate_hz, std::uint64_t seed);

  /// Frame k (bytes) sent at glove time t_us, with k and t_us increasing: appends the datagrams
  /// that leave now to out (a frame held back by the reorder impairment leaves after the next one).
  void send(std::uint64_t k, std::uint64_t t_us, std::string_view bytes, std::vector<Datagram>& out);

  const NetStats& stats() const { return stats_; }
  const Impairments& params() const { return p_; }
  bool in_burst() const { return bad_; }

 private:
  bool burst_drop();
  void emit(Datagram d, std::uint64_t t_us, std::vector<Datagram>& out);
  std::uint64_t depart_after_holds(std::uint64_t t_us);

  Impairments p_;
  double p_good_to_bad_ = 0.0;  ///< per frame
  double p_bad_to_good_ = 1.0;  ///< per frame
  DetRng rng_;                  ///< i.i.d. loss, duplicate, reorder, uniform jitter (the glove's stream 20)
  DetRng burst_rng_;            ///< Gilbert-Elliott chain (stream 21)
  DetRng wifi_rng_;             ///< wifi profile (stream 22)
  bool bad_ = false;
  bool have_held_ = false;
  Datagram held_;
  // wifi profile
  bool holds_started_ = false;
  double next_short_us_ = 0.0;
  double next_spike_us_ = 0.0;
  std::uint64_t hold_until_us_ = 0;
  std::uint64_t last_depart_us_ = 0;
  std::uint64_t last_at_us_ = 0;
  NetStats stats_;
};

}  // namespace g2u::glove
