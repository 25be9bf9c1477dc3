// Test helper: protocol v1 datagrams of a shipped scenario, from the virtual glove's model (the same
// synthetic IMUs and firmware core as `g2u glove-sim`), with their glove-time receive stamps.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "g2u/types.hpp"
#include "glove/glove_model.hpp"
#include "glove/scenario.hpp"

namespace g2u::test {

struct RecordedDatagram {
  std::string bytes;
  TimeUs now_us = 0;  ///< console receive time: the glove clock plus a fixed 2 ms transport delay
};

/// Datagrams of scenario `name` (data/scenarios) over [0, seconds), default layout and rate.
inline std::vector<RecordedDatagram> scenario_datagrams(const std::string& name, double seconds,
                                                        std::uint64_t seed = 1, double rate_hz = 200.0) {
  const glove::ScenarioSpec spec =
      glove::load_scenario_file(glove::resolve_scenario(name, glove::default_scenario_dir()));
  glove::GloveModelParams p;
  p.seed = seed;
  p.rate_hz = rate_hz;
  glove::GloveModel model(p, glove::imu_params_for(spec, p.layout_mask),
                          std::make_shared<glove::Scenario>(spec, seed));
  std::vector<RecordedDatagram> out;
  const auto n = static_cast<std::uint64_t>(seconds * rate_hz);
  for (std::uint64_t k = 0; k < n; ++k) {
    const glove::ModelFrame f = model.frame(k);
    if (f.bytes.empty()) continue;
    out.push_back({std::string(f.bytes), static_cast<TimeUs>(f.t_us) + 2000});
  }
  return out;
}

}  // namespace g2u::test
