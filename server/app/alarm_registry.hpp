// The console's active alarms, by code (docs/api.md, "Alarms"): the one place that decides when an
// alarm event is due. Pure: the engine broadcasts and records the events it returns.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/snapshot.hpp"

namespace g2u::app {

class AlarmRegistry {
 public:
  /// Raises `code` (or changes its message). Returns the "alarm" event's fields
  /// ({code, active: true, message}) when that changed what operators see; nullopt when the alarm
  /// was already up with this message. since_ms stays that of the first raise.
  std::optional<nlohmann::json> raise(const std::string& code, const std::string& message, std::int64_t t_ms);
  /// Clears `code`. Returns the event's fields ({code, active: false, message: ""}) when it was up.
  std::optional<nlohmann::json> clear(const std::string& code);

  bool active(const std::string& code) const { return alarms_.count(code) != 0; }
  /// The active alarms, ordered by code (the snapshot's `alarms`).
  std::vector<api::Alarm> list() const;

 private:
  std::map<std::string, api::Alarm> alarms_;
};

}  // namespace g2u::app
