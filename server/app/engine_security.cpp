// Glove frame authentication in the engine (docs/security.md): the operator's pairing, the gate's
// refusals and the resume mark. The checks themselves are app/glove_gate.hpp.
#include <chrono>
#include <cstdio>

#include "app/engine.hpp"

namespace g2u::app {

void Engine::load_pairing() {
  pairing_path_ = pairing_path(options_.data_dir, config().operator_name);
  pairing_ = app::load_pairing(pairing_path_);  // throws naming the file when it is bad or readable by others
  if (!pairing_) {
    gate_ = GloveGate();
    return;
  }
  if (!config().glove_id.empty() && config().glove_id != pairing_->glove_id) {
    throw std::runtime_error("settings glove_id is '" + config().glove_id + "' but operator '" +
                             config().operator_name + "' is paired with glove '" + pairing_->glove_id +
                             "' (" + pairing_path_ + "): pair that glove, or change glove_id");
  }
  gate_ = GloveGate(*pairing_);
  roster_ = GloveRoster(pairing_->glove_id);
  std::printf("g2u serve: glove frames must be authenticated: paired with %s\n", pairing_->glove_id.c_str());
  std::fflush(stdout);
}

void Engine::save_pairing_mark() {
  if (!pairing_ || !gate_.mark()) return;
  pairing_->resume = gate_.mark();
  try {
    save_pairing(pairing_path_, *pairing_);
  } catch (const std::exception& e) {  // the flight goes on; a restart may then accept older frames
    std::fprintf(stderr, "g2u serve: cannot save the glove's resume mark: %s\n", e.what());
  }
}

void Engine::refuse_glove(RejectReason reason, TimeUs now_us) {
  rejects_.add(reason);
  raise_alarm("glove_auth", gate_.alarm_message(), now_us);
}

std::uint32_t Engine::sim_glove_boot(const std::optional<ReplayMark>& resume) {
  const auto unix_s =
      std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch())
          .count();
  const auto boot = static_cast<std::uint32_t>(unix_s);
  return resume && resume->boot >= boot ? resume->boot + 1 : boot;
}

}  // namespace g2u::app
