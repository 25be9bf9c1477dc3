// JSON rendering of the live state snapshot and of WebSocket events (shapes in docs/api.md).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "api/snapshot.hpp"

namespace g2u::api {

nlohmann::json to_json(const Snapshot& s);
/// {"type":"event","kind":kind,"t_ms":t_ms, ...fields}
std::string event_message(const std::string& kind, std::int64_t t_ms, nlohmann::json fields);

}  // namespace g2u::api
