// MAVLink codec speed: encoding a velocity setpoint, parsing a mixed telemetry stream.
#include <benchmark/benchmark.h>

#include <vector>

#include "uav/mavlink/codec.hpp"

namespace {

using namespace g2u::mavlink;

void BM_MavlinkEncodeSetpoint(benchmark::State& state) {
  Encoder e(255, 190);
  SetPositionTargetLocalNed sp;
  sp.target_system = 1;
  sp.target_component = 1;
  sp.coordinate_frame = kFrameBodyNed;
  sp.type_mask = type_mask::kVelocityYawRate;
  std::array<std::uint8_t, kMaxFrameLen> out{};
  std::uint32_t t = 0;
  for (auto _ : state) {
    sp.time_boot_ms = t++;
    sp.vx_m_s = 1.5f + static_cast<float>(t & 7);
    benchmark::DoNotOptimize(e.encode_into(sp, out));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_MavlinkEncodeSetpoint);

// A telemetry mix like a PX4 stream: attitude and position at high rate, the rest slower.
std::vector<std::uint8_t> telemetry(int frames, int* count) {
  Encoder e(1, 1);
  std::vector<std::uint8_t> s;
  *count = 0;
  for (int i = 0; i < frames; ++i) {
    std::vector<std::uint8_t> f;
    const auto fi = static_cast<float>(i);
    switch (i % 8) {
      case 0:
        f = e.encode(Heartbeat{0x00060000, 2, 12, 157, 4, 3});
        break;
      case 1:
      case 4:
        f = e.encode(Attitude{static_cast<std::uint32_t>(i), 0.01f * fi, -0.2f, 3.0f, 0.1f, 0.2f, 0.3f});
        break;
      case 2:
      case 5:
        f = e.encode(LocalPositionNed{static_cast<std::uint32_t>(i), fi, 2, -10, 0.5f, -0.5f, 0.1f});
        break;
      case 3:
        f = e.encode(ExtendedSysState{0, kLandedInAir});
        break;
      case 6: {
        BatteryStatus b;
        b.voltages_mV = {4100, 4100, 4100, 4100, 0xFFFF, 0xFFFF, 0xFFFF, 0xFFFF, 0xFFFF, 0xFFFF};
        b.battery_remaining_pct = 70;
        f = e.encode(b);
        break;
      }
      default: {
        SysStatus ss;
        ss.voltage_battery_mV = 16000;
        ss.load_permille = 400;
        f = e.encode(ss);
      }
    }
    s.insert(s.end(), f.begin(), f.end());
    ++*count;
  }
  return s;
}

void BM_MavlinkParseTelemetry(benchmark::State& state) {
  int count = 0;
  const auto stream = telemetry(4096, &count);
  const auto chunk = static_cast<std::size_t>(state.range(0));
  Frame f;
  std::size_t frames = 0;
  for (auto _ : state) {
    Parser p;
    for (std::size_t off = 0; off < stream.size(); off += chunk) {
      p.push(std::span(stream.data() + off, std::min(chunk, stream.size() - off)));
      while (p.next(f)) {
        benchmark::DoNotOptimize(f.msgid);
        ++frames;
      }
    }
  }
  if (frames != static_cast<std::size_t>(count) * state.iterations()) state.SkipWithError("lost frames");
  state.SetBytesProcessed(static_cast<std::int64_t>(stream.size()) * state.iterations());
  state.SetItemsProcessed(static_cast<std::int64_t>(count) * state.iterations());
}
BENCHMARK(BM_MavlinkParseTelemetry)->Arg(1)->Arg(64)->Arg(1400);

void BM_MavlinkParseAndDecode(benchmark::State& state) {
  int count = 0;
  const auto stream = telemetry(4096, &count);
  Frame f;
  for (auto _ : state) {
    Parser p;
    p.push(stream);
    while (p.next(f)) {
      auto m = decode(f);
      benchmark::DoNotOptimize(m);
    }
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(stream.size()) * state.iterations());
  state.SetItemsProcessed(static_cast<std::int64_t>(count) * state.iterations());
}
BENCHMARK(BM_MavlinkParseAndDecode);

}  // namespace
