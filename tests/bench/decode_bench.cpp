// Speed of the protocol v1 decoder on a realistic frame (wrist with magnetometer + 3 fingers).
#include <benchmark/benchmark.h>

#include <string>

#include "g2u/frame_decoder.hpp"
#include "g2u/glove_auth.hpp"

namespace {

// Numbers as the firmware encoder writes them: acc 4 decimals, gyr 3, mag 2, battery 3.
const std::string kFrame =
    R"({"v":1,"glove":"G2U-01","seq":1234567,"t_us":98765432101,"imu":{)"
    R"("wrist":{"acc":[0.0123,-0.0456,0.9987],"gyr":[12.345,-3.210,0.456],"mag":[21.37,-3.52,-40.18]},)"
    R"("index":{"acc":[0.1234,0.0567,0.9765],"gyr":[-45.678,120.004,-7.250]},)"
    R"("middle":{"acc":[0.2345,-0.0321,0.9611],"gyr":[-40.112,118.760,-6.981]},)"
    R"("ring":{"acc":[0.2012,-0.0411,0.9702],"gyr":[-38.009,101.337,-5.004]}},)"
    R"("bat_v":3.921,"btn":0})";

void BM_DecodeWristPlus3Fingers(benchmark::State& state) {
  g2u::FrameDecoder dec;
  g2u::GloveFrame frame;
  if (dec.decode(kFrame, frame) != g2u::RejectReason::none) {
    state.SkipWithError(dec.last_detail().c_str());
    return;
  }
  for (auto _ : state) {
    const auto r = dec.decode(kFrame, frame);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(frame);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * kFrame.size()));
}
BENCHMARK(BM_DecodeWristPlus3Fingers);

// The cost of a typical reject (a bad array length deep in the frame).
void BM_DecodeRejectLate(benchmark::State& state) {
  std::string bad = kFrame;
  bad.replace(bad.find("-5.004]"), 7, "]");
  g2u::FrameDecoder dec;
  g2u::GloveFrame frame;
  for (auto _ : state) {
    const auto r = dec.decode(bad, frame);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_DecodeRejectLate);

// What a paired glove adds per datagram: the HMAC-SHA256 tag over the signed frame (docs/protocol.md,
// "Authenticated frames"), checked before decoding; the keyed state is copied, not rebuilt.
void BM_VerifyTag(benchmark::State& state) {
  g2u::GloveKey key{};
  for (std::size_t i = 0; i < key.size(); ++i) key[i] = static_cast<std::uint8_t>(i);
  const g2u::GloveAuthenticator auth(key);
  const std::string signed_frame = auth.sign(kFrame, 42);
  if (auth.verify(signed_frame) != g2u::RejectReason::none) {
    state.SkipWithError("the signed frame does not verify");
    return;
  }
  for (auto _ : state) {
    const auto r = auth.verify(signed_frame);
    benchmark::DoNotOptimize(r);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * signed_frame.size()));
}
BENCHMARK(BM_VerifyTag);

// A forged datagram costs the same HMAC and nothing after it (no JSON is parsed).
void BM_VerifyForgedTag(benchmark::State& state) {
  g2u::GloveKey key{};
  const g2u::GloveAuthenticator auth(key);
  std::string forged = auth.sign(kFrame, 42);
  forged[forged.size() - 3] = forged[forged.size() - 3] == '0' ? '1' : '0';
  for (auto _ : state) {
    const auto r = auth.verify(forged);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_VerifyForgedTag);

}  // namespace
