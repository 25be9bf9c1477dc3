// Console configuration: every tunable of the pipeline and the console, as one JSON document with
// field-level validation (docs/config.md). Loaded from a file at start, changed by PUT /api/config.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "g2u/pipeline.hpp"
#include "storage/recorder_options.hpp"
#include "uav/sim/multicopter.hpp"

namespace g2u::app {

struct ConfigError {
  std::string field;    ///< JSON path, e.g. "haptics.speed_thresholds_m_s"
  std::string message;  ///< what is wrong and what is allowed
};
using ConfigErrors = std::vector<ConfigError>;

struct Config {
  PipelineParams pipeline;
  sim::MulticopterParams sim;
  storage::RecorderOptions recorder;
  std::string glove_id;                          ///< obey this glove; empty: the first one heard
  std::string operator_name = "default";         ///< whose calibration profile is used
  double takeoff_alt_m = 1.5;                    ///< default takeoff altitude, m
  std::int64_t session_end_silence_ms = 30'000;  ///< a session ends after this much glove silence
  std::int64_t retention_max_mb = 0;  ///< storage.retention_max_mb (recorder.retention_max_bytes follows)

  std::vector<double> speed_thresholds() const;
};

/// One tunable: its JSON path, unit and bounds, bound to a field of a Config.
struct ConfigField {
  std::string path;         ///< "mapping.max_speed_m_s"
  std::string unit;         ///< "m/s", "deg", "" ...
  std::string description;  ///< one line for docs/config.md and the settings page
  double min = 0.0, max = 0.0;
  enum class Kind { number, integer, boolean, choice, text, number_list } kind = Kind::number;
  std::vector<std::string> choices;  ///< for Kind::choice
  std::function<nlohmann::json(const Config&)> get;
  std::function<void(Config&, const nlohmann::json&)> set;  ///< value already type/bound checked
};

/// The table of every tunable (the single source of to_json, validation and docs/config.md).
const std::vector<ConfigField>& config_fields();

nlohmann::json to_json(const Config& c);
/// Applies the fields present in j onto c (a partial document changes only what it names).
/// Unknown fields, wrong types and out-of-range values are errors; cross-field rules are checked
/// on the result. On any error c is left unchanged.
ConfigErrors apply_json(Config& c, const nlohmann::json& j);

/// The geofence as a session's config snapshot keeps it (docs/api.md "SessionConfigSnapshot"):
/// {enabled, min_ned_m, max_ned_m, margin_m}. Not a setting: `g2u serve` takes it from the world.
nlohmann::json geofence_to_json(const GeofenceParams& g);
/// Throws std::runtime_error naming the field when `j` is not such an object.
GeofenceParams geofence_from_json(const nlohmann::json& j);
/// The defaults, with derived fields set (use this rather than Config{}).
Config default_config();
/// Reads a config file (JSON) over the defaults. Throws std::runtime_error naming the file, the
/// line for syntax errors, and every field error.
Config load_config_file(const std::string& path);
/// Markdown table of every field (docs/config.md is generated from it: `g2u config --doc`).
std::string config_markdown();

}  // namespace g2u::app
