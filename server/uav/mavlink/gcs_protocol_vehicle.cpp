// GcsProtocol, the vehicle's side of a flight: takeoff and landing, its words (STATUSTEXT and
// refusal reasons), the flight phases and the facts they are judged from.
#include <cctype>
#include <cmath>
#include <iterator>
#include <limits>

#include "uav/mavlink/flight_modes.hpp"
#include "uav/mavlink/gcs_protocol.hpp"

namespace g2u::mavlink {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

/// Words by which ArduPilot's and PX4's texts name what they refuse ("PreArm: ...", "Arming
/// denied: ...", "Preflight Fail: ...", "Mode change to GUIDED failed: ..."); nullptr: any text.
const char* const* keywords_of(std::uint16_t command) {
  static const char* const kArm[] = {"arm", "preflight", nullptr};
  static const char* const kMode[] = {"mode", nullptr};
  static const char* const kTakeoff[] = {"takeoff", "take off", nullptr};
  static const char* const kLand[] = {"land", nullptr};
  static const char* const kGripper[] = {"grip", nullptr};
  switch (command) {
    case kCmdComponentArmDisarm:
      return kArm;
    case kCmdDoSetMode:
      return kMode;
    case kCmdNavTakeoff:
      return kTakeoff;
    case kCmdNavLand:
      return kLand;
    case kCmdDoGripper:
      return kGripper;
    default:
      return nullptr;
  }
}

bool names(const std::string& text, const char* const* words) {
  std::string lower(text);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (; words != nullptr && *words != nullptr; ++words) {
    if (lower.find(*words) != std::string::npos) return true;
  }
  return false;
}

bool refused_by_vehicle(CommandOutcome o) {
  return o == CommandOutcome::temporarily_rejected || o == CommandOutcome::denied ||
         o == CommandOutcome::unsupported || o == CommandOutcome::failed;
}

}  // namespace

const char* mav_result_name(std::uint8_t r) {
  static const char* const kNames[] = {
      "MAV_RESULT_ACCEPTED",         "MAV_RESULT_TEMPORARILY_REJECTED",
      "MAV_RESULT_DENIED",           "MAV_RESULT_UNSUPPORTED",
      "MAV_RESULT_FAILED",           "MAV_RESULT_IN_PROGRESS",
      "MAV_RESULT_CANCELLED",        "MAV_RESULT_COMMAND_LONG_ONLY",
      "MAV_RESULT_COMMAND_INT_ONLY", "MAV_RESULT_COMMAND_UNSUPPORTED_MAV_FRAME"};
  if (r == 255) return "no ACK";
  return r < std::size(kNames) ? kNames[r] : "MAV_RESULT_UNKNOWN";
}

std::string describe(const CommandResult& r, const std::string& action) {
  switch (r.outcome) {
    case CommandOutcome::accepted:
      return action + " accepted";
    case CommandOutcome::timeout:
      return action + " timed out: no answer from the vehicle after " + std::to_string(r.attempts) +
             " transmission(s)";
    case CommandOutcome::no_link:
      return action + " refused: no link to the vehicle";
    case CommandOutcome::link_lost:
      return action + " failed: the link to the vehicle was lost";
    case CommandOutcome::queue_full:
      return action + " refused: too many commands pending";
    case CommandOutcome::invalid:
      return action + " refused: parameter out of range";
    default:
      break;
  }
  std::string why = r.reason.empty() ? "the autopilot gave no reason" : r.reason;
  return action + " refused: " + why + " (" + mav_result_name(r.mav_result) + ")";
}

std::uint32_t GcsProtocol::takeoff(double alt_m, TimeUs now_us) {
  if (!std::isfinite(alt_m) || alt_m <= 0.0 || alt_m > 1000.0) {
    return commands_.refuse(kCmdNavTakeoff, CommandOutcome::invalid);
  }
  std::uint32_t ticket = 0;
  if (autopilot_ == kAutopilotPx4) {
    // An OFFBOARD switch during AUTO.TAKEOFF would end the takeoff: engaged after it instead.
    if (mode_.ticket == 0) mode_ = ModeState{};
    const double home_m = readiness_.home_set ? readiness_.home_amsl_m : home_amsl_mm_ / 1000.0;
    const bool home = readiness_.home_set || home_known_;
    const float amsl_m = home ? static_cast<float>(home_m + alt_m) : kNaN;
    ticket = submit(kCmdNavTakeoff, {0, 0, 0, kNaN, kNaN, kNaN, amsl_m}, now_us);
  } else {
    // ArduCopter takes off only in GUIDED: ask for it first (commands go out in order).
    if (autopilot_ == kAutopilotArdupilot && link_ok_ && !in_control_mode(autopilot_, custom_mode_)) {
      submit(kCmdDoSetMode, {1, static_cast<float>(control_mode_for(autopilot_)), 0, 0, 0, 0, 0}, now_us);
    }
    ticket = submit(kCmdNavTakeoff, {0, 0, 0, 0, 0, 0, static_cast<float>(alt_m)}, now_us);
  }
  takeoff_ticket_ = ticket;
  px4_takeoff_mode_seen_ = false;
  flow_.takeoff_requested(alt_m, facts(), now_us);
  return ticket;
}

std::uint32_t GcsProtocol::land(TimeUs now_us) {
  if (mode_.ticket == 0) mode_ = ModeState{};  // nothing may take it out of its landing
  const std::uint32_t ticket = submit(kCmdNavLand, {0, 0, 0, 0, 0, 0, 0}, now_us);
  if (link_ok_) flow_.land_requested(now_us);
  return ticket;
}

double GcsProtocol::height_m() const {
  if (global_height_known_) return global_height_m_;
  if (!link_ok_ || telemetry_.now_us == 0) return std::numeric_limits<double>::quiet_NaN();
  return telemetry_.altitude_m();
}

FlightFacts GcsProtocol::facts() const {
  FlightFacts f;
  f.link_ok = link_ok_;
  f.armed = telemetry_.armed;
  f.landed = telemetry_.landed;
  f.height_m = height_m();
  f.autopilot_takeoff_done = autopilot_ == kAutopilotPx4 && px4_takeoff_mode_seen_ &&
                             telemetry_.mode == "AUTO.LOITER" && telemetry_.landed == LandedState::in_air;
  return f;
}

void GcsProtocol::step_texts(TimeUs now_us, GcsOutput& out) {
  assembler_.poll(now_us, new_texts_);
  for (AutopilotText& t : new_texts_) {
    if (recent_texts_.size() >= kRecentTexts) recent_texts_.pop_front();
    recent_texts_.push_back(t);
    out.texts.push_back(std::move(t));
  }
  new_texts_.clear();
}

std::string GcsProtocol::warnings_since(TimeUs since_us, std::uint16_t command) const {
  // Texts that name the command's subject when there are any (another command's refusal may
  // arrive in the same window), else every warning.
  const char* const* words = keywords_of(command);
  bool named = false;
  for (const AutopilotText& t : recent_texts_) {
    named = named || (t.now_us >= since_us && t.severity <= kSeverityWarning && names(t.text, words));
  }
  std::string why;
  for (const AutopilotText& t : recent_texts_) {
    if (t.now_us < since_us || t.severity > kSeverityWarning) continue;
    if (named && !names(t.text, words)) continue;
    if (why.find(t.text) != std::string::npos) continue;  // repeated pre-arm messages
    if (!why.empty()) why += "; ";
    why += t.text;
  }
  return why;
}

// A refused command is held for refusal_reason_wait_us after its ACK: ArduPilot and PX4 send the
// reason as STATUSTEXT around the COMMAND_ACK, PX4 often after it and in several texts. The reason
// is every warning (or worse) that arrived from the command's first transmission until then, so
// the refusal of an earlier command does not explain this one.
void GcsProtocol::release_results(std::vector<CommandResult> fresh, TimeUs now_us, GcsOutput& out) {
  for (CommandResult& r : fresh) {
    if (refused_by_vehicle(r.outcome)) {
      held_.push_back({std::move(r), now_us});
    } else {
      out.results.push_back(std::move(r));
    }
  }
  for (auto it = held_.begin(); it != held_.end();) {
    if (now_us - it->acked_us >= params_.refusal_reason_wait_us) {
      it->result.reason = warnings_since(it->acked_us - it->result.latency_us, it->result.command);
      out.results.push_back(std::move(it->result));
      it = held_.erase(it);
    } else {
      ++it;
    }
  }
}

void GcsProtocol::step_flow(TimeUs now_us, GcsOutput& out) {
  if (flow_.phase() == FlightPhase::taking_off && telemetry_.mode == "AUTO.TAKEOFF") {
    px4_takeoff_mode_seen_ = true;
  }
  const FlightPhase before = flow_.phase();
  std::vector<FlowEvent> events;
  events.swap(pending_flow_);
  flow_.update(facts(), now_us, events);
  for (FlowEvent& e : events) {
    if (e.kind == FlowEventKind::takeoff_failed) {
      const std::string why = warnings_since(now_us - params_.flow.climb_timeout_us, kCmdNavTakeoff);
      if (!why.empty() && e.message.find(why) == std::string::npos) e.message += " (autopilot: " + why + ")";
    }
    out.flow.push_back(std::move(e));
  }
  // The takeoff is over (complete, or failed in the air): the glove flies from here.
  if (before == FlightPhase::taking_off && flow_.phase() == FlightPhase::flying) request_control_mode();
}

}  // namespace g2u::mavlink
