// The console's deterministic core (see session_core.hpp).
#include "app/session_core.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "app/calibration_wizard.hpp"
#include "storage/telemetry_pack.hpp"

namespace g2u::app {

SessionCore::SessionCore(const Config& config) : config_(config), pipeline_(config.pipeline) {}

void SessionCore::restart(const Config& config) {
  config_ = config;
  pipeline_ = Pipeline(config.pipeline);
  telemetry_ = Telemetry{};
  clock_ = GloveClock{};
}

namespace {
// The saved state: magic, the build's version, the size of Pipeline::State, its bytes, then the
// packed telemetry. A different version or size means another layout: refused, not guessed.
constexpr char kStateMagic[4] = {'G', '2', 'U', 'S'};
std::string state_tag() {
  return std::string(G2U_VERSION) + "/" + std::to_string(sizeof(Pipeline::State)) + "/1";
}
}  // namespace

std::string SessionCore::save_state() const {
  const Pipeline::State ps = pipeline_.state();
  const std::string tag = state_tag();
  std::string out(kStateMagic, sizeof kStateMagic);
  out += static_cast<char>(tag.size());
  out += tag;
  out.append(reinterpret_cast<const char*>(&ps), sizeof ps);
  out.append(reinterpret_cast<const char*>(&clock_), sizeof clock_);
  out += storage::pack_telemetry(telemetry_);
  return out;
}

bool SessionCore::load_state(std::string_view bytes, std::string* why) {
  auto fail = [why](const std::string& w) {
    if (why) *why = w;
    return false;
  };
  if (bytes.size() < 5 || std::memcmp(bytes.data(), kStateMagic, sizeof kStateMagic) != 0) {
    return fail("not a saved console state");
  }
  const std::size_t tag_len = static_cast<unsigned char>(bytes[4]);
  if (bytes.size() < 5 + tag_len) return fail("the saved state is truncated");
  const std::string_view tag = bytes.substr(5, tag_len);
  if (tag != state_tag()) {
    return fail("the session began mid-flight in another build (" + std::string(tag) + ", this is " +
                state_tag() + "): its starting state cannot be restored exactly");
  }
  const std::size_t at = 5 + tag_len;
  if (bytes.size() < at + sizeof(Pipeline::State) + sizeof(GloveClock))
    return fail("the saved state is truncated");
  Pipeline::State ps;
  std::memcpy(&ps, bytes.data() + at, sizeof ps);
  GloveClock clock;
  std::memcpy(&clock, bytes.data() + at + sizeof ps, sizeof clock);
  const auto t = storage::unpack_telemetry(bytes.substr(at + sizeof ps + sizeof clock));
  if (!t) return fail("the saved telemetry is damaged");
  pipeline_.set_state(ps);
  clock_ = clock;
  telemetry_ = *t;
  return true;
}

SessionCore::FrameStep SessionCore::on_frame(const GloveFrame& frame, TimeUs now_us) {
  // A late or duplicated frame goes back by a few frames: left alone (the sequence tracker judges
  // it). A reboot goes back by seconds: continue one nominal frame period after the last frame.
  constexpr std::uint64_t kNominalStepUs = 5'000;
  GloveFrame f = frame;
  if (clock_.started && frame.t_us + kGloveRebootUs < clock_.last_raw_us) {
    clock_.offset_us = static_cast<std::int64_t>(clock_.last_mapped_us + kNominalStepUs) -
                       static_cast<std::int64_t>(frame.t_us);
  }
  f.t_us = static_cast<std::uint64_t>(static_cast<std::int64_t>(frame.t_us) + clock_.offset_us);
  clock_.started = true;
  clock_.last_raw_us = frame.t_us;
  clock_.last_mapped_us = std::max(clock_.last_mapped_us, f.t_us);
  FrameStep step;
  step.frame = pipeline_.on_frame(f, now_us);
  if (step.frame.used) step.decision = pipeline_.decide(telemetry_, now_us);
  return step;
}

HapticDecision SessionCore::on_telemetry(const Telemetry& t) {
  telemetry_ = t;
  return pipeline_.haptics(t, t.now_us);
}

SessionCore::TickStep SessionCore::on_tick(TimeUs now_us) {
  return {pipeline_.decide(telemetry_, now_us), pipeline_.haptics(telemetry_, now_us)};
}

void SessionCore::on_operator(const nlohmann::json& request, TimeUs now_us) {
  const std::string op = request.value("op", "");
  if (op == "reset_pose") {
    pipeline_.apply({OperatorOp::reset_pose, 0.0}, now_us);
  } else if (op == "hold") {
    pipeline_.apply({OperatorOp::hold, 0.0}, now_us);
  } else if (op == "takeoff") {
    if (!request.contains("alt_m") || !request["alt_m"].is_number())
      throw std::invalid_argument("takeoff without alt_m");
    pipeline_.apply({OperatorOp::takeoff, request["alt_m"].get<double>()}, now_us);
  } else if (op == "config") {
    Config next = config_;
    const ConfigErrors errors = apply_json(next, request.at("config"));
    if (!errors.empty())
      throw std::invalid_argument("config: " + errors.front().field + ": " + errors.front().message);
    config_ = next;
    pipeline_.set_params(config_.pipeline);
  } else if (op == "calibration") {
    config_.pipeline.calibration = calibration_from_json(request.at("calibration"));
    pipeline_.set_params(config_.pipeline);
  } else {
    throw std::invalid_argument("unknown operator request '" + op + "'");
  }
}

}  // namespace g2u::app
