// Active alarms and their events (alarm_registry.hpp).
#include "app/alarm_registry.hpp"

namespace g2u::app {

std::optional<nlohmann::json> AlarmRegistry::raise(const std::string& code, const std::string& message,
                                                   std::int64_t t_ms) {
  auto [it, inserted] = alarms_.try_emplace(code);
  if (!inserted && it->second.message == message) return std::nullopt;
  it->second = {code, message, inserted ? t_ms : it->second.since_ms};
  return nlohmann::json{{"code", code}, {"active", true}, {"message", message}};
}

std::optional<nlohmann::json> AlarmRegistry::clear(const std::string& code) {
  if (alarms_.erase(code) == 0) return std::nullopt;
  return nlohmann::json{{"code", code}, {"active", false}, {"message", ""}};
}

std::vector<api::Alarm> AlarmRegistry::list() const {
  std::vector<api::Alarm> out;
  out.reserve(alarms_.size());
  for (const auto& [code, a] : alarms_) out.push_back(a);
  return out;
}

}  // namespace g2u::app
