// Session replay: recorded inputs -> SessionCore -> commands and haptic cues, compared exactly.
#include "app/session_replay.hpp"

#include <bit>
#include <sstream>
#include <stdexcept>

#include "app/calibration_wizard.hpp"
#include "app/session_core.hpp"
#include "g2u/frame_decoder.hpp"
#include "storage/session_store.hpp"
#include "storage/streams.hpp"
#include "storage/telemetry_pack.hpp"

namespace g2u::app {

namespace {

// Bitwise equality (NaN equals NaN, -0 differs from +0): replay must be exact.
bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

bool same(const FlightCommand& a, const FlightCommand& b) {
  return a.now_us == b.now_us && same_bits(a.forward_m_s, b.forward_m_s) &&
         same_bits(a.right_m_s, b.right_m_s) && same_bits(a.down_m_s, b.down_m_s) &&
         same_bits(a.yaw_rate_deg_s, b.yaw_rate_deg_s) &&
         same_bits(a.altitude_target_m, b.altitude_target_m) && a.gripper == b.gripper &&
         a.motion_enabled == b.motion_enabled && a.glove_fresh == b.glove_fresh;
}

bool same(const HapticCue& a, const HapticCue& b) {
  return a.level == b.level && same_bits(a.intensity, b.intensity) && a.pattern == b.pattern &&
         a.period_ms == b.period_ms && a.ttl_ms == b.ttl_ms;
}

std::string describe(const FlightCommand& c) {
  std::ostringstream o;
  o.precision(17);
  o << "t=" << c.now_us << " fwd=" << c.forward_m_s << " right=" << c.right_m_s << " down=" << c.down_m_s
    << " yaw=" << c.yaw_rate_deg_s << " alt=" << c.altitude_target_m << " motion=" << c.motion_enabled;
  return o.str();
}

// Compares produced outputs with the recorded ones as they come.
class Comparator {
 public:
  Comparator(std::vector<storage::CommandRow> commands, std::vector<storage::HapticRow> haptics,
             ReplayReport& r)
      : commands_(std::move(commands)), haptics_(std::move(haptics)), r_(r) {
    r_.commands_recorded = commands_.size();
    r_.haptics_recorded = haptics_.size();
  }
  void command(TimeUs now_us, const FlightCommand& c) {
    const std::size_t i = r_.commands_replayed++;
    if (i >= commands_.size())
      return note("command #" + std::to_string(i) + " at " + std::to_string(now_us) + ": not recorded",
                  r_.command_differences);
    const auto& rec = commands_[i];
    if (rec.now_us != now_us || !same(rec.command, c)) {
      note("command #" + std::to_string(i) + ": recorded {" + describe(rec.command) + "} replayed {" +
               describe(c) + "}",
           r_.command_differences);
    }
  }
  void haptic(TimeUs now_us, const HapticCue& c) {
    const std::size_t i = r_.haptics_replayed++;
    if (i >= haptics_.size())
      return note("haptic cue #" + std::to_string(i) + ": not recorded", r_.haptic_differences);
    const auto& rec = haptics_[i];
    if (rec.now_us != now_us || !same(rec.cue, c)) {
      note("haptic cue #" + std::to_string(i) + " at " + std::to_string(now_us) + ": recorded level " +
               std::to_string(rec.cue.level) + ", replayed level " + std::to_string(c.level),
           r_.haptic_differences);
    }
  }
  void finish() {
    if (r_.commands_replayed < commands_.size() && !r_.first_difference) {
      r_.first_difference = "replay produced " + std::to_string(r_.commands_replayed) +
                            " commands, the session recorded " + std::to_string(commands_.size());
    }
    if (r_.haptics_replayed < haptics_.size() && !r_.first_difference) {
      r_.first_difference = "replay produced " + std::to_string(r_.haptics_replayed) +
                            " haptic cues, the session recorded " + std::to_string(haptics_.size());
    }
  }

 private:
  void note(const std::string& what, std::size_t& counter) {
    ++counter;
    if (!r_.first_difference) r_.first_difference = what;
  }
  std::vector<storage::CommandRow> commands_;
  std::vector<storage::HapticRow> haptics_;
  ReplayReport& r_;
};

}  // namespace

Config session_config(const storage::SessionStore& store, std::int64_t id) {
  const auto info = store.info(id);
  if (!info) throw std::runtime_error("no session " + std::to_string(id));
  const nlohmann::json snap = nlohmann::json::parse(info->config_json, nullptr, false);
  Config c = default_config();
  if (snap.is_discarded() || !snap.is_object())
    throw std::runtime_error("session " + std::to_string(id) + ": unreadable config snapshot");
  if (snap.contains("config")) {
    // Recorded before the stale-glove ramp existed: that console zeroed only at stale_after_ms.
    const nlohmann::json* safety = snap["config"].contains("safety") ? &snap["config"]["safety"] : nullptr;
    if (safety != nullptr && safety->is_object() && !safety->contains("ramp_after_ms") &&
        safety->contains("stale_after_ms") && (*safety)["stale_after_ms"].is_number()) {
      const double stale = (*safety)["stale_after_ms"].get<double>();
      c.pipeline.arbiter.ramp_after_ms = c.pipeline.arbiter.zero_after_ms = stale;
    }
    const ConfigErrors errors = apply_json(c, snap["config"]);
    if (!errors.empty()) {
      throw std::runtime_error("session " + std::to_string(id) +
                               ": config snapshot: " + errors.front().field + ": " + errors.front().message);
    }
  }
  if (snap.contains("calibration")) c.pipeline.calibration = calibration_from_json(snap["calibration"]);
  // Recorded before the geofence existed: none (those consoles gave no bounds cue).
  if (snap.contains("geofence")) c.pipeline.haptics.geofence = geofence_from_json(snap["geofence"]);
  return c;
}

ReplayReport replay_session(const storage::SessionStore& store, std::int64_t id,
                            const std::function<void(std::size_t, std::size_t)>& progress) {
  SessionCore core(session_config(store, id));
  // A session that began mid-flight starts from the console's state at that moment.
  const auto info = store.info(id);
  std::string why;
  if (info && !info->start_state.empty() && !core.load_state(info->start_state, &why)) {
    throw std::runtime_error("session " + std::to_string(id) + ": " + why);
  }
  const std::vector<storage::InputRow> inputs = store.inputs(id);
  ReplayReport report;
  Comparator compare(store.commands(id), store.haptics(id), report);
  FrameDecoder decoder;
  GloveFrame frame;
  for (const storage::InputRow& in : inputs) {
    ++report.inputs;
    switch (in.kind) {
      case storage::InputKind::glove_datagram: {
        ++report.frames;
        if (decoder.decode(in.payload, frame) != RejectReason::none) {
          throw std::runtime_error("recorded datagram does not decode: " + decoder.last_detail());
        }
        const auto step = core.on_frame(frame, in.now_us);
        if (step.decision) compare.command(in.now_us, step.decision->command);
        break;
      }
      case storage::InputKind::telemetry: {
        ++report.telemetry;
        const auto t = storage::unpack_telemetry(in.payload);
        if (!t) throw std::runtime_error("recorded telemetry does not unpack");
        const HapticDecision h = core.on_telemetry(*t);
        if (h.send) compare.haptic(t->now_us, h.cue);
        break;
      }
      case storage::InputKind::tick: {
        ++report.ticks;
        const auto step = core.on_tick(in.now_us);
        compare.command(in.now_us, step.decision.command);
        if (step.haptic.send) compare.haptic(in.now_us, step.haptic.cue);
        break;
      }
      case storage::InputKind::operator_input: {
        ++report.operator_inputs;
        core.on_operator(nlohmann::json::parse(in.payload), in.now_us);
        break;
      }
    }
    if (progress && report.inputs % 20000 == 0) progress(report.inputs, inputs.size());
  }
  compare.finish();
  if (progress) progress(report.inputs, inputs.size());
  return report;
}

}  // namespace g2u::app
