// Whole-pipeline benchmark: decode one protocol v1 datagram (wrist + thumb, index, middle) and run
// every stage through the safety arbiter, as the console does for each glove frame.
#include <benchmark/benchmark.h>

#include "app/config.hpp"
#include "app/glove_frames.hpp"
#include "app/session_core.hpp"
#include "g2u/frame_decoder.hpp"

namespace {

using namespace g2u;

void run_pipeline(benchmark::State& state, const char* scenario, WristFilterKind kind) {
  const auto datagrams = test::scenario_datagrams(scenario, 60.0);
  app::Config config = app::default_config();
  config.pipeline.wrist.kind = kind;
  app::SessionCore core(config);
  core.on_operator({{"op", "reset_pose"}}, 0);
  FrameDecoder decoder;
  GloveFrame frame;
  std::size_t i = 0;
  // Frames keep their recorded time stamps; when the list wraps, the glove clock jumps back, which
  // the sequence tracker treats as a restart (a realistic, rare path): keep the list long.
  for (auto _ : state) {
    const auto& d = datagrams[i];
    if (decoder.decode(d.bytes, frame) != RejectReason::none) state.SkipWithError("decode failed");
    auto step = core.on_frame(frame, d.now_us);
    benchmark::DoNotOptimize(step);
    if (++i == datagrams.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(std::to_string(datagrams.front().bytes.size()) + " B datagrams");
}

void BM_DecodeAndPipeline_Robust(benchmark::State& s) { run_pipeline(s, "flight", WristFilterKind::robust); }
void BM_DecodeAndPipeline_Madgwick(benchmark::State& s) {
  run_pipeline(s, "flight", WristFilterKind::madgwick);
}

BENCHMARK(BM_DecodeAndPipeline_Robust)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_DecodeAndPipeline_Madgwick)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace
