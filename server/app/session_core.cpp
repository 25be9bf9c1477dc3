// The console's deterministic core (see session_core.hpp).
#include "app/session_core.hpp"

#include <stdexcept>

#include "app/calibration_wizard.hpp"

namespace g2u::app {

SessionCore::SessionCore(const Config& config) : config_(config), pipeline_(config.pipeline) {}

void SessionCore::restart(const Config& config) {
  config_ = config;
  pipeline_ = Pipeline(config.pipeline);
  telemetry_ = Telemetry{};
}

SessionCore::FrameStep SessionCore::on_frame(const GloveFrame& frame, TimeUs now_us) {
  FrameStep step;
  step.frame = pipeline_.on_frame(frame, now_us);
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
    if (!request.contains("alt_m") || !request["alt_m"].is_number()) throw std::invalid_argument("takeoff without alt_m");
    pipeline_.apply({OperatorOp::takeoff, request["alt_m"].get<double>()}, now_us);
  } else if (op == "config") {
    Config next = config_;
    const ConfigErrors errors = apply_json(next, request.at("config"));
    if (!errors.empty()) throw std::invalid_argument("config: " + errors.front().field + ": " + errors.front().message);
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
