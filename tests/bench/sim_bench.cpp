// Simulator throughput: substeps per second in hover, in forward flight with gusts, and in the
// warehouse world (collision checks against every obstacle each substep).
#include <benchmark/benchmark.h>

#include <string>

#include "uav/sim/multicopter.hpp"

namespace {

using g2u::sim::Multicopter;

// A pack that never runs flat, so millions of iterations stay in flight (no critical-battery landing).
g2u::sim::MulticopterParams endless() {
  g2u::sim::MulticopterParams p;
  p.battery.capacity_mah = 1e15;
  return p;
}

Multicopter flying(g2u::sim::World w) {
  Multicopter m(endless(), std::move(w));
  m.arm();
  m.takeoff(2.0);
  for (int i = 0; i < 500; ++i) m.step(0.02);
  m.set_velocity({3.0, 0.5, 0.0, 10.0});
  return m;
}

// One iteration = one 20 ms step (10 substeps of 2 ms), the console's 50 Hz telemetry tick.
void report(benchmark::State& state) {
  state.counters["substeps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * 10.0, benchmark::Counter::kIsRate);
  state.counters["sim_s_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * 0.02, benchmark::Counter::kIsRate);
}

void BM_SimHover(benchmark::State& state) {
  Multicopter m = flying({});
  m.hold();
  for (auto _ : state) {
    m.step(0.02);
    benchmark::DoNotOptimize(m.state().pos_ned_m);
  }
  if (m.state().phase != g2u::sim::Phase::in_air) state.SkipWithError("not flying at the end");
  report(state);
}
BENCHMARK(BM_SimHover);

void BM_SimForwardFlightWithGusts(benchmark::State& state) {
  g2u::sim::World w;
  w.bounds_min_ned_m = {-1e6, -1e6, -50};
  w.bounds_max_ned_m = {1e6, 1e6, 0};
  w.wind = {4.0, 30.0, 1.5, 2.0, 7};
  Multicopter m = flying(w);
  for (auto _ : state) {
    m.step(0.02);
    benchmark::DoNotOptimize(m.telemetry());
  }
  if (m.state().phase != g2u::sim::Phase::in_air) state.SkipWithError("not flying at the end");
  report(state);
}
BENCHMARK(BM_SimForwardFlightWithGusts);

void BM_SimWarehouse(benchmark::State& state) {
  const auto load = g2u::sim::load_world_file(std::string(G2U_SOURCE_DIR) + "/data/worlds/warehouse.json");
  if (!load.world) {
    state.SkipWithError(load.error.c_str());
    return;
  }
  Multicopter m = flying(*load.world);
  for (auto _ : state) {
    m.step(0.02);
    benchmark::DoNotOptimize(m.telemetry());
    if (m.state().pos_ned_m.x > 20.0) m.set_velocity({-3.0, 0.0, 0.0, 0.0});
    if (m.state().pos_ned_m.x < 1.0) m.set_velocity({3.0, 0.0, 0.0, 0.0});
  }
  if (m.state().phase != g2u::sim::Phase::in_air) state.SkipWithError("not flying at the end");
  report(state);
}
BENCHMARK(BM_SimWarehouse);

}  // namespace
