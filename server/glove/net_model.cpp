// Network impairments without sockets (see net_model.hpp).
#include "glove/net_model.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace g2u::glove {
namespace {

std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}

bool in(double x, double lo, double hi) { return std::isfinite(x) && x >= lo && x <= hi; }

/// Exponential deviate of the given mean (us), from a uniform in [0, 1) (1 - u is in (0, 1]).
double exponential(DetRng& rng, double mean) { return -mean * std::log(1.0 - rng.uniform()); }

std::string validate_wifi(const WifiJitter& w) {
  const auto range = [](double lo, double hi) { return in(lo, 0.0, 60000.0) && in(hi, lo, 60000.0); };
  if (!range(w.base_min_ms, w.base_max_ms) || !range(w.short_hold_min_ms, w.short_hold_max_ms) ||
      !range(w.spike_min_ms, w.spike_max_ms)) {
    return "jitter profile wifi: every [min, max] must satisfy 0 <= min <= max <= 60000 ms";
  }
  if (!in(w.short_hold_rate_hz, 0.0, 1000.0) || !in(w.spike_rate_hz, 0.0, 1000.0) ||
      !in(w.release_gap_ms, 0.0, 1000.0)) {
    return "jitter profile wifi: rates must be in [0, 1000] 1/s and release_gap_ms in [0, 1000] ms";
  }
  return "";
}

}  // namespace

const char* to_string(JitterProfile j) { return j == JitterProfile::wifi ? "wifi" : "none"; }

std::string validate(const Impairments& p, double rate_hz) {
  if (!in(rate_hz, 1e-3, 1e6)) return "frame rate must be positive, got " + num(rate_hz) + " Hz";
  if (!in(p.loss, 0.0, 1.0) || p.loss >= 1.0)
    return "--loss: expected a probability in [0, 1), got " + num(p.loss);
  if (!in(p.duplicate, 0.0, 1.0))
    return "--duplicate: expected a probability in [0, 1], got " + num(p.duplicate);
  if (!in(p.reorder, 0.0, 1.0)) return "--reorder: expected a probability in [0, 1], got " + num(p.reorder);
  if (!in(p.jitter_ms, 0.0, 10000.0)) return "--jitter-ms: expected [0, 10000] ms, got " + num(p.jitter_ms);
  const double period_ms = 1000.0 / rate_hz;
  if (p.burst_ms != 0.0 || p.burst_every_s != 0.0) {
    if (p.burst_ms == 0.0 || p.burst_every_s == 0.0)
      return "--burst-ms and --burst-every go together (give both)";
    if (!in(p.burst_ms, period_ms, 60000.0)) {
      return "--burst-ms: a burst lasts at least one frame period (" + num(period_ms) + " ms at " +
             num(rate_hz) + " Hz) and at most 60000 ms, got " + num(p.burst_ms);
    }
    if (!in(p.burst_every_s, 0.0, 86400.0) || p.burst_every_s * 1000.0 < p.burst_ms + period_ms) {
      return "--burst-every: the mean time between burst starts must be at least the burst length plus one "
             "frame (" +
             num((p.burst_ms + period_ms) / 1000.0) + " s) and at most 86400 s, got " + num(p.burst_every_s);
    }
  }
  if (p.jitter_profile == JitterProfile::wifi) {
    if (p.jitter_ms != 0.0)
      return "--jitter-ms and --jitter-profile wifi exclude each other (the profile has its own latency)";
    return validate_wifi(p.wifi);
  }
  return "";
}

NetworkModel::NetworkModel(const Impairments& p, double rate_hz, std::uint64_t seed)
    : p_(p),
      rng_(DetRng::derive(seed, 20)),
      burst_rng_(DetRng::derive(seed, 21)),
      wifi_rng_(DetRng::derive(seed, 22)) {
  const std::string why = validate(p, rate_hz);
  if (!why.empty()) throw std::invalid_argument(why);
  if (p.burst_ms > 0.0) {
    const double period_ms = 1000.0 / rate_hz;
    // Mean sojourns: bad = period / p_bg = burst_ms; good = period / p_gb = burst_every - burst_ms.
    p_bad_to_good_ = std::fmin(1.0, period_ms / p.burst_ms);
    p_good_to_bad_ = std::fmin(1.0, period_ms / (p.burst_every_s * 1000.0 - p.burst_ms));
  }
}

bool NetworkModel::burst_drop() {
  if (p_.burst_ms <= 0.0) return false;
  if (bad_) {
    if (burst_rng_.chance(p_bad_to_good_)) bad_ = false;
  } else if (burst_rng_.chance(p_good_to_bad_)) {
    bad_ = true;
    ++stats_.bursts;
  }
  return bad_;
}

std::uint64_t NetworkModel::depart_after_holds(std::uint64_t t_us) {
  const WifiJitter& w = p_.wifi;
  const double inf = std::numeric_limits<double>::infinity();
  const auto first = [&](double rate_hz) {
    return rate_hz > 0.0 ? exponential(wifi_rng_, 1e6 / rate_hz) : inf;
  };
  const double t = static_cast<double>(t_us);
  if (!holds_started_) {
    holds_started_ = true;
    next_short_us_ = t + first(w.short_hold_rate_hz);
    next_spike_us_ = t + first(w.spike_rate_hz);
  }
  // Every hold that has begun by now; the ones still running keep the frame queued.
  const auto run = [&](double& next_us, double rate_hz, double min_ms, double max_ms, std::uint64_t& count) {
    while (next_us <= t) {
      const double end_us = next_us + wifi_rng_.uniform(min_ms, max_ms) * 1000.0;
      ++count;
      if (end_us > static_cast<double>(hold_until_us_)) hold_until_us_ = static_cast<std::uint64_t>(end_us);
      next_us += exponential(wifi_rng_, 1e6 / rate_hz);
    }
  };
  run(next_short_us_, w.short_hold_rate_hz, w.short_hold_min_ms, w.short_hold_max_ms, stats_.short_holds);
  run(next_spike_us_, w.spike_rate_hz, w.spike_min_ms, w.spike_max_ms, stats_.spikes);
  if (hold_until_us_ > t_us) {
    ++stats_.held;
    return hold_until_us_;
  }
  return t_us;
}

void NetworkModel::emit(Datagram d, std::uint64_t t_us, std::vector<Datagram>& out) {
  if (p_.jitter_profile == JitterProfile::wifi) {
    const WifiJitter& w = p_.wifi;
    const std::uint64_t depart = depart_after_holds(t_us);
    const auto gap = static_cast<std::uint64_t>(w.release_gap_ms * 1000.0);
    std::uint64_t at = 0;
    if (depart > t_us && depart == last_depart_us_) {
      at = last_at_us_ + gap;  // queued behind the same hold: leaves right after the previous one
    } else {
      at = depart + static_cast<std::uint64_t>(wifi_rng_.uniform(w.base_min_ms, w.base_max_ms) * 1000.0);
      if (last_at_us_ != 0 && at < last_at_us_ + gap) at = last_at_us_ + gap;  // one radio queue: FIFO
    }
    last_depart_us_ = depart;
    last_at_us_ = at;
    d.at_us = at;
  } else if (p_.jitter_ms > 0.0) {
    d.at_us = t_us + static_cast<std::uint64_t>(rng_.uniform(0.0, p_.jitter_ms) * 1000.0);
  } else {
    d.at_us = t_us;
  }
  out.push_back(std::move(d));
}

void NetworkModel::send(std::uint64_t k, std::uint64_t t_us, std::string_view bytes,
                        std::vector<Datagram>& out) {
  if (burst_drop()) {
    ++stats_.lost;
    ++stats_.burst_lost;
    return;
  }
  if (rng_.chance(p_.loss)) {
    ++stats_.lost;
    return;
  }
  Datagram d{std::string(bytes), k, 0, false};
  const bool dup = rng_.chance(p_.duplicate);
  if (!have_held_ && rng_.chance(p_.reorder)) {
    held_ = d;
    have_held_ = true;
    ++stats_.reordered;
    if (dup) {  // the copy goes out now, the original after the next frame
      ++stats_.duplicated;
      d.duplicate = true;
      emit(std::move(d), t_us, out);
    }
    return;
  }
  if (dup) {
    ++stats_.duplicated;
    Datagram copy = d;
    copy.duplicate = true;
    emit(std::move(d), t_us, out);
    emit(std::move(copy), t_us, out);
  } else {
    emit(std::move(d), t_us, out);
  }
  if (have_held_) {
    have_held_ = false;
    emit(std::move(held_), t_us, out);
  }
}

}  // namespace g2u::glove
