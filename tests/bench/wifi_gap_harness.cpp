// g2u_wifi_gap_bench: the stale-glove ramp against a simulated Wi-Fi link, in simulated time (not a
// timing benchmark). Glove model -> network model (glove/net_model.hpp: Gilbert-Elliott bursts,
// the `wifi` jitter profile) -> arrival times -> the safety arbiter, and the whole pipeline, deciding
// at every frame and at the 50 Hz control tick. Prints, per rule, the false zero-commands for gaps
// under 60 ms (goal 0) and the time from the last frame to zero velocity (goal <= 150 ms).
// docs/performance.md "Stale glove over Wi-Fi" has the figures.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/config.hpp"
#include "g2u/frame_decoder.hpp"
#include "g2u/pipeline.hpp"
#include "g2u/safety_arbiter.hpp"
#include "glove/glove_model.hpp"
#include "glove/net_model.hpp"
#include "glove/scenario.hpp"

namespace {

using namespace g2u;

constexpr TimeUs kTickUs = 20000;  // the engine's 50 Hz control tick
constexpr double kShortGapMs = 60.0;

struct Options {
  double minutes = 10.0;
  std::uint64_t seed = 1;
  double rate_hz = 200.0;
  glove::Impairments net;
  bool pipeline = true;
  bool check = false;
};

struct Arrival {
  TimeUs at_us = 0;
  std::uint64_t k = 0;
};

/// Per-gap bookkeeping between two accepted frames, fed every decision in time order.
class GapTracker {
 public:
  static constexpr double kEdges[] = {10, 30, 60, 130, 250};
  struct Result {
    std::uint64_t gaps = 0, short_gaps = 0, false_zero_gaps = 0, false_zero_decisions = 0;
    std::uint64_t ramped_gaps = 0, zero_gaps = 0, not_restored = 0, hist[6] = {};
    std::vector<double> to_zero_ms;
    double max_gap_ms = 0.0;
  };

  void frame(TimeUs at_us) {
    if (have_) close(at_us);
    have_ = true;
    last_us_ = at_us;
    changed_ = false;
    zero_at_us_ = -1;
    changed_decisions_ = 0;
    at_frame_ = true;
  }
  /// changed: the gap rule ramped or zeroed the command (or motion was disabled); zero: velocity 0.
  void decision(TimeUs now_us, bool changed, bool zero) {
    if (!have_) return;
    if (at_frame_ && now_us == last_us_) {
      if (changed) ++r_.not_restored;  // the first decision after a frame must be unscaled
      at_frame_ = false;
      return;
    }
    if (changed) {
      changed_ = true;
      ++changed_decisions_;
    }
    if (zero && zero_at_us_ < 0) zero_at_us_ = now_us;
  }
  Result& result() { return r_; }

 private:
  void close(TimeUs next_us) {
    const double gap_ms = static_cast<double>(next_us - last_us_) * 1e-3;
    ++r_.gaps;
    r_.max_gap_ms = std::max(r_.max_gap_ms, gap_ms);
    int c = 0;
    while (c < 5 && gap_ms >= kEdges[c]) ++c;
    ++r_.hist[c];
    if (gap_ms < kShortGapMs) {
      ++r_.short_gaps;
      if (changed_) {
        ++r_.false_zero_gaps;
        r_.false_zero_decisions += changed_decisions_;
      }
    }
    if (changed_) ++r_.ramped_gaps;
    if (zero_at_us_ >= 0) {
      ++r_.zero_gaps;
      r_.to_zero_ms.push_back(static_cast<double>(zero_at_us_ - last_us_) * 1e-3);
    }
  }
  Result r_;
  bool have_ = false, changed_ = false, at_frame_ = false;
  TimeUs last_us_ = 0, zero_at_us_ = -1;
  std::uint64_t changed_decisions_ = 0;
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, rank > 0 ? rank - 1 : 0)];
}

Telemetry flying(TimeUs now_us) {
  Telemetry t;
  t.now_us = now_us;
  t.link_ok = true;
  t.armed = true;
  t.landed = LandedState::in_air;
  t.pos_ned_m = {0, 0, -2.0};
  return t;
}

/// Walks arrivals and 50 Hz ticks in time order: on_frame(arrival) for each arrival (it decides
/// itself), decide(now) at each tick. Ticks that coincide with an arrival come after it.
template <class OnFrame, class Decide>
void drive(const std::vector<Arrival>& arrivals, TimeUs first_tick_us, TimeUs end_us, OnFrame on_frame,
           Decide decide) {
  std::size_t i = 0;
  for (TimeUs tick = first_tick_us; tick < end_us || i < arrivals.size();) {
    if (i < arrivals.size() && (arrivals[i].at_us <= tick || tick >= end_us)) {
      on_frame(arrivals[i++]);
    } else {
      decide(tick);
      tick += kTickUs;
    }
  }
}

/// The arbiter alone, a constant intent (2 m/s forward, 1 m/s right, 10 deg/s yaw) from every frame.
GapTracker::Result run_arbiter(const std::vector<Arrival>& arrivals, TimeUs first_tick, TimeUs end_us,
                               const SafetyArbiterParams& p) {
  SafetyArbiter arbiter(p);
  SafetyInput in;
  in.intent.forward_m_s = 2.0;
  in.intent.right_m_s = 1.0;
  in.intent.yaw_rate_deg_s = 10.0;
  in.intent.motion_requested = true;
  in.reference_set = true;
  GapTracker gaps;
  bool have = false;
  std::uint64_t last_k = 0;
  const auto decide = [&](TimeUs now) {
    const SafetyOutput o = arbiter.update(in, flying(now), now);
    gaps.decision(now, o.alarms.glove_gap || o.alarms.glove_stale, o.command.forward_m_s == 0.0);
  };
  drive(
      arrivals, first_tick, end_us,
      [&](const Arrival& a) {
        if (have && a.k <= last_k) return;  // late or duplicate: the sequence tracker drops it
        have = true;
        last_k = a.k;
        in.has_intent = true;
        in.glove_t_us = a.k;
        in.frame_now_us = a.at_us;
        gaps.frame(a.at_us);
        decide(a.at_us);
      },
      decide);
  return gaps.result();
}

struct PipelineRun {
  GapTracker::Result gaps;
  std::uint64_t frames_used = 0;
  /// Frames whose command was zero although the gap-free run's command for the same frame moved
  /// (>= 0.2 m/s or >= 2 deg/s), by the last gap of >= 10 ms within 1 s before them: none, a
  /// 10-60 ms gap (a false hover from anywhere in the pipeline, e.g. re-acquisition), >= 60 ms.
  std::uint64_t zeroed[3] = {};
  std::uint64_t zeroed_gaps[3] = {};  ///< the same, counting each gap once
};

struct Velocity {
  double forward = 0.0, right = 0.0, yaw = 0.0;
};

bool moving(const Velocity& v, double min_m_s, double min_deg_s) {
  return std::hypot(v.forward, v.right) >= min_m_s || std::fabs(v.yaw) >= min_deg_s;
}

/// The whole pipeline on the virtual glove's frames (`flight`, looped). reference[k] is the command
/// after frame k with every frame delivered 2 ms after it was sent; empty to compute it.
PipelineRun run_pipeline(const std::vector<std::string>& bytes, const std::vector<Arrival>& arrivals,
                         TimeUs first_tick, TimeUs end_us, std::vector<Velocity>& reference) {
  const bool make_reference = reference.empty();
  if (make_reference) reference.resize(bytes.size());
  Pipeline pipeline(app::default_config().pipeline);
  pipeline.apply({OperatorOp::reset_pose, 0.0}, 0);
  FrameDecoder decoder;
  GloveFrame frame;
  PipelineRun run;
  GapTracker gaps;
  TimeUs last_used_us = -1, gap_end_us = -1, counted_gap_us = -1;
  double gap_ms = 0.0;  // the last gap of >= 10 ms
  const auto decide = [&](TimeUs now) {
    const Pipeline::Decision d = pipeline.decide(flying(now), now);
    gaps.decision(now, d.alarms.glove_gap || d.alarms.glove_stale, d.alarms.gap_scale == 0.0);
    return Velocity{d.command.forward_m_s, d.command.right_m_s, d.command.yaw_rate_deg_s};
  };
  drive(
      arrivals, first_tick, end_us,
      [&](const Arrival& a) {
        if (decoder.decode(bytes[a.k], frame) != RejectReason::none) std::abort();
        if (!pipeline.on_frame(frame, a.at_us).used) return;
        ++run.frames_used;
        if (last_used_us >= 0 && a.at_us - last_used_us >= 10'000) {
          gap_ms = static_cast<double>(a.at_us - last_used_us) * 1e-3;
          gap_end_us = a.at_us;
        }
        last_used_us = a.at_us;
        gaps.frame(a.at_us);
        const Velocity v = decide(a.at_us);
        if (make_reference) {
          reference[a.k] = v;
        } else if (!moving(v, 1e-9, 1e-9) && moving(reference[a.k], 0.2, 2.0)) {
          const bool recent = gap_end_us >= 0 && a.at_us - gap_end_us <= 1'000'000;
          const int c = !recent ? 0 : gap_ms < kShortGapMs ? 1 : 2;
          ++run.zeroed[c];
          if (recent && counted_gap_us != gap_end_us) ++run.zeroed_gaps[c];
          if (recent) counted_gap_us = gap_end_us;
        }
      },
      decide);
  run.gaps = gaps.result();
  return run;
}

void print_rule(const char* name, const GapTracker::Result& r) {
  const auto u = [](std::uint64_t x) { return static_cast<unsigned long long>(x); };
  std::printf(
      "| %-30s | %llu | %llu | %llu | %llu | %.1f | %.1f | %.1f | %llu |\n", name, u(r.false_zero_gaps),
      u(r.hist[1] + r.hist[2]), u(r.ramped_gaps), u(r.zero_gaps), percentile(r.to_zero_ms, 0.5),
      percentile(r.to_zero_ms, 0.99),
      r.to_zero_ms.empty() ? std::nan("") : *std::max_element(r.to_zero_ms.begin(), r.to_zero_ms.end()),
      u(r.not_restored));
}

bool parse(int argc, char** argv, Options& o) {
  o.net.jitter_profile = glove::JitterProfile::wifi;
  o.net.burst_ms = 30.0;
  o.net.burst_every_s = 10.0;
  o.net.loss = 0.002;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto next = [&]() -> double {
      if (i + 1 >= argc) throw std::runtime_error(a + ": missing value");
      char* end = nullptr;
      const double v = std::strtod(argv[++i], &end);
      if (end == nullptr || *end != '\0' || !std::isfinite(v))
        throw std::runtime_error(a + ": expected a number");
      return v;
    };
    if (a == "--minutes")
      o.minutes = next();
    else if (a == "--seed")
      o.seed = static_cast<std::uint64_t>(next());
    else if (a == "--burst-ms")
      o.net.burst_ms = next();
    else if (a == "--burst-every")
      o.net.burst_every_s = next();
    else if (a == "--loss")
      o.net.loss = next();
    else if (a == "--spike-rate")
      o.net.wifi.spike_rate_hz = next();
    else if (a == "--short-hold-rate")
      o.net.wifi.short_hold_rate_hz = next();
    else if (a == "--no-pipeline")
      o.pipeline = false;
    else if (a == "--check")
      o.check = true;
    else if (a == "--help") {
      std::printf(
          "usage: g2u_wifi_gap_bench [--minutes 10] [--seed 1] [--burst-ms 30] [--burst-every 10]\n"
          "       [--loss 0.002] [--spike-rate 0.2] [--short-hold-rate 1] [--no-pipeline] [--check]\n"
          "--check: exit 1 unless the default rule has 0 false zeros, every zero within 150 ms and\n"
          "every returning frame restoring the command at once.\n");
      return false;
    } else
      throw std::runtime_error("unknown option " + a);
  }
  const std::string why = glove::validate(o.net, o.rate_hz);
  if (!why.empty()) throw std::runtime_error(why);
  if (!(o.minutes > 0.0)) throw std::runtime_error("--minutes must be positive");
  return true;
}

int run(const Options& o) {
  const auto n = static_cast<std::uint64_t>(o.minutes * 60.0 * o.rate_hz);
  glove::ScenarioSpec spec =
      glove::load_scenario_file(glove::resolve_scenario("flight", glove::default_scenario_dir()));
  spec.loop = true;
  glove::GloveModelParams gp;
  gp.seed = o.seed;
  gp.rate_hz = o.rate_hz;
  glove::GloveModel model(gp, glove::imu_params_for(spec, gp.layout_mask),
                          std::make_shared<glove::Scenario>(spec, o.seed));
  glove::NetworkModel net(o.net, o.rate_hz, o.seed);
  std::vector<std::string> bytes(n);
  std::vector<Arrival> ideal, wifi;
  std::vector<glove::Datagram> out;
  for (std::uint64_t k = 0; k < n; ++k) {
    const glove::ModelFrame f = model.frame(k);
    bytes[k] = std::string(f.bytes);
    ideal.push_back({static_cast<TimeUs>(f.t_us) + 2000, k});
    out.clear();
    net.send(k, f.t_us, f.bytes, out);
    for (const glove::Datagram& d : out) wifi.push_back({static_cast<TimeUs>(d.at_us), d.k});
  }
  std::stable_sort(wifi.begin(), wifi.end(),
                   [](const Arrival& a, const Arrival& b) { return a.at_us < b.at_us; });
  // The tick's phase against the glove clock, from the seed (the console's timer is not synchronised).
  glove::DetRng phase_rng(glove::DetRng::derive(o.seed, 99));
  const TimeUs first_tick =
      static_cast<TimeUs>(gp.t0_us) + static_cast<TimeUs>(phase_rng.uniform(0.0, kTickUs));
  const TimeUs end_us = static_cast<TimeUs>(model.t_us_of(n));

  const glove::NetStats& s = net.stats();
  std::printf(
      "g2u_wifi_gap_bench: %.1f simulated min at %g Hz, seed %llu, glove-sim options --jitter-profile %s "
      "--burst-ms %g --burst-every %g --loss %g (spike rate %g/s, short holds %g/s)\n",
      o.minutes, o.rate_hz, static_cast<unsigned long long>(o.seed), glove::to_string(o.net.jitter_profile),
      o.net.burst_ms, o.net.burst_every_s, o.net.loss, o.net.wifi.spike_rate_hz,
      o.net.wifi.short_hold_rate_hz);
  std::printf(
      "network: frames %llu, delivered %zu, lost %llu (bursts %llu with %llu frames), spikes %llu, "
      "short holds %llu, datagrams held %llu; 50 Hz tick phase %.2f ms\n",
      static_cast<unsigned long long>(n), wifi.size(), static_cast<unsigned long long>(s.lost),
      static_cast<unsigned long long>(s.bursts), static_cast<unsigned long long>(s.burst_lost),
      static_cast<unsigned long long>(s.spikes), static_cast<unsigned long long>(s.short_holds),
      static_cast<unsigned long long>(s.held),
      static_cast<double>(first_tick - static_cast<TimeUs>(gp.t0_us)) * 1e-3);

  SafetyArbiterParams def;
  SafetyArbiterParams late = def;
  late.zero_after_ms = 150.0;
  SafetyArbiterParams legacy = def;
  legacy.ramp_after_ms = legacy.zero_after_ms = legacy.stale_after_ms;
  const GapTracker::Result r_def = run_arbiter(wifi, first_tick, end_us, def);
  const GapTracker::Result r_late = run_arbiter(wifi, first_tick, end_us, late);
  const GapTracker::Result r_legacy = run_arbiter(wifi, first_tick, end_us, legacy);
  std::printf(
      "gaps between accepted frames: %llu; < 10 ms %llu, 10-30 %llu, 30-60 %llu, 60-130 %llu, 130-250 %llu, "
      ">= 250 %llu; longest %.1f ms\n",
      static_cast<unsigned long long>(r_def.gaps), static_cast<unsigned long long>(r_def.hist[0]),
      static_cast<unsigned long long>(r_def.hist[1]), static_cast<unsigned long long>(r_def.hist[2]),
      static_cast<unsigned long long>(r_def.hist[3]), static_cast<unsigned long long>(r_def.hist[4]),
      static_cast<unsigned long long>(r_def.hist[5]), r_def.max_gap_ms);
  std::printf(
      "\n| rule | false zeros (gaps < 60 ms) | gaps 10-60 ms | ramped gaps | zeroed gaps | "
      "last frame -> zero p50 ms | p99 ms | max ms | not restored "
      "|\n|---|---|---|---|---|---|---|---|---|\n");
  print_rule("arbiter, ramp 60 -> 130 ms", r_def);
  print_rule("arbiter, ramp 60 -> 150 ms", r_late);
  print_rule("arbiter, old: hover after 250", r_legacy);
  bool ok = r_def.false_zero_gaps == 0 && r_def.not_restored == 0 &&
            (r_def.to_zero_ms.empty() ||
             *std::max_element(r_def.to_zero_ms.begin(), r_def.to_zero_ms.end()) <= 150.0);
  if (o.pipeline) {
    std::vector<Velocity> reference;
    run_pipeline(bytes, ideal, first_tick, end_us, reference);
    const PipelineRun p = run_pipeline(bytes, wifi, first_tick, end_us, reference);
    print_rule("pipeline, ramp 60 -> 130 ms", p.gaps);
    const auto u = [](std::uint64_t x) { return static_cast<unsigned long long>(x); };
    std::printf(
        "\n(arbiter: a constant intent from every frame; pipeline: the flight scenario looped, default "
        "config.)\npipeline: frames used %llu. Commands zero although the gap-free run's moved (>= 0.2 m/s "
        "or 2 deg/s), from anywhere in the pipeline (not in the goal below):\n"
        "  within 1 s after a 10-60 ms gap: %llu frames, after %llu of the %llu such gaps\n"
        "  within 1 s after a longer gap: %llu frames, after %llu gaps; with no gap before: %llu frames\n",
        u(p.frames_used), u(p.zeroed[1]), u(p.zeroed_gaps[1]), u(p.gaps.hist[1] + p.gaps.hist[2]),
        u(p.zeroed[2]), u(p.zeroed_gaps[2]), u(p.zeroed[0]));
    ok = ok && p.gaps.false_zero_gaps == 0 && p.gaps.not_restored == 0;
  }
  std::printf(
      "\ngoals (default rule): 0 false zeros for gaps < 60 ms, zero within 150 ms of the last frame: %s\n",
      ok ? "met" : "NOT met");
  return o.check && !ok ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  try {
    if (!parse(argc, argv, o)) return 0;
    return run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "g2u_wifi_gap_bench: %s\n", e.what());
    return 2;
  }
}
