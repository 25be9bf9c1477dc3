// Console configuration: the table of tunables, JSON mapping, validation, docs.
#include "app/config.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace g2u::app {

using nlohmann::json;
using Kind = ConfigField::Kind;

std::vector<double> Config::speed_thresholds() const {
  const auto& t = pipeline.haptics.thresholds_m_s;
  return std::vector<double>(t.begin(), t.end());
}

namespace {

// Table builders: a field bound to a member reached through an accessor lambda.
ConfigField described(std::string path, std::string unit, std::string desc, double lo, double hi, Kind kind) {
  ConfigField f;
  f.path = std::move(path);
  f.unit = std::move(unit);
  f.description = std::move(desc);
  f.min = lo;
  f.max = hi;
  f.kind = kind;
  return f;
}

template <class Get>
ConfigField number(std::string path, std::string unit, std::string desc, double lo, double hi, Get ref) {
  ConfigField f = described(std::move(path), std::move(unit), std::move(desc), lo, hi, Kind::number);
  f.get = [ref](const Config& c) { return json(ref(const_cast<Config&>(c))); };
  f.set = [ref](Config& c, const json& v) { ref(c) = v.get<double>(); };
  return f;
}

template <class Get>
ConfigField integer(std::string path, std::string unit, std::string desc, double lo, double hi, Get ref) {
  ConfigField f = described(std::move(path), std::move(unit), std::move(desc), lo, hi, Kind::integer);
  f.get = [ref](const Config& c) { return json(ref(const_cast<Config&>(c))); };
  f.set = [ref](Config& c, const json& v) {
    ref(c) = static_cast<std::remove_reference_t<decltype(ref(c))>>(v.get<std::int64_t>());
  };
  return f;
}

template <class Get>
ConfigField boolean(std::string path, std::string desc, Get ref) {
  ConfigField f;
  f.path = std::move(path);
  f.description = std::move(desc);
  f.kind = Kind::boolean;
  f.get = [ref](const Config& c) { return json(ref(const_cast<Config&>(c))); };
  f.set = [ref](Config& c, const json& v) { ref(c) = v.get<bool>(); };
  return f;
}

std::vector<ConfigField> axis_fields(const std::string& name, const std::string& what,
                                     AxisShape& (*axis)(Config&)) {
  return {
      number("mapping." + name + ".deadzone_deg", "deg", what + ": no command within this angle", 0, 30,
             [axis](Config& c) -> double& { return axis(c).deadzone_deg; }),
      number("mapping." + name + ".full_scale_deg", "deg", what + ": full command at this angle", 5, 90,
             [axis](Config& c) -> double& { return axis(c).full_scale_deg; }),
      number("mapping." + name + ".expo", "", what + ": 0 linear .. 1 cubic", 0, 1,
             [axis](Config& c) -> double& { return axis(c).expo; }),
  };
}

std::vector<ConfigField> build_fields() {
  std::vector<ConfigField> f;
  auto add = [&f](ConfigField x) { f.push_back(std::move(x)); };
  auto add_all = [&f](std::vector<ConfigField> xs) {
    for (auto& x : xs) f.push_back(std::move(x));
  };

  ConfigField glove_id;
  glove_id.path = "glove.id";
  glove_id.description = "obey this glove id; empty: the first glove heard";
  glove_id.kind = Kind::text;
  glove_id.get = [](const Config& c) { return json(c.glove_id); };
  glove_id.set = [](Config& c, const json& v) { c.glove_id = v.get<std::string>(); };
  add(glove_id);
  add(integer("glove.median_half_width", "samples",
              "median filter half-width n (window 2n+1) for gloves that do not filter on board; 0 off", 0, 7,
              [](Config& c) -> int& { return c.pipeline.median_half_width; }));

  ConfigField filter;
  filter.path = "wrist.filter";
  filter.description = "wrist estimator: robust (bias and disturbance aware) or madgwick";
  filter.kind = Kind::choice;
  filter.choices = {"robust", "madgwick"};
  filter.get = [](const Config& c) { return json(to_string(c.pipeline.wrist.kind)); };
  filter.set = [](Config& c, const json& v) {
    parse_wrist_filter_kind(v.get<std::string>().c_str(), c.pipeline.wrist.kind);
  };
  add(filter);
  add(boolean("wrist.use_mag", "use the magnetometer for heading (false: 6-axis, e.g. indoors near steel)",
              [](Config& c) -> bool& { return c.pipeline.wrist.use_mag; }));
  add(number("wrist.madgwick_beta", "", "Madgwick gradient-descent gain", 0, 2,
             [](Config& c) -> double& { return c.pipeline.wrist.madgwick.beta; }));
  add(number("fingers.tau_s", "s", "finger complementary filter time constant", 0.02, 5,
             [](Config& c) -> double& { return c.pipeline.fingers.tau_s; }));

  add_all(axis_fields("forward", "forward/back tilt",
                      [](Config& c) -> AxisShape& { return c.pipeline.mapping.forward; }));
  add_all(axis_fields("right", "left/right tilt",
                      [](Config& c) -> AxisShape& { return c.pipeline.mapping.right; }));
  add_all(axis_fields("yaw", "yaw", [](Config& c) -> AxisShape& { return c.pipeline.mapping.yaw; }));
  add(number("mapping.max_speed_m_s", "m/s", "horizontal speed at full tilt", 0.1, 15,
             [](Config& c) -> double& { return c.pipeline.mapping.max_speed_m_s; }));
  add(number("mapping.max_yaw_rate_deg_s", "deg/s", "yaw rate at full yaw", 1, 180,
             [](Config& c) -> double& { return c.pipeline.mapping.max_yaw_rate_deg_s; }));
  add(number("mapping.altitude_step_m", "m", "altitude change of one flick gesture", 0.1, 5,
             [](Config& c) -> double& { return c.pipeline.mapping.step_m; }));

  add(number("reference.lock_holdoff_ms", "ms",
             "Finger Lock stays engaged this long after the hand returns to neutral", 0, 5000,
             [](Config& c) -> double& { return c.pipeline.reference.lock_holdoff_ms; }));
  add(number("reference.zero_back_rate_deg_s", "deg/s", "Zero-back alignment rate (0 off)", 0, 5,
             [](Config& c) -> double& { return c.pipeline.reference.zero_back_rate_deg_s; }));
  add(number("reference.zero_back_max_deg", "deg", "Zero-back works only this close to neutral", 0, 10,
             [](Config& c) -> double& { return c.pipeline.reference.zero_back_max_deg; }));

  add(number("gestures.grip_close_closure", "", "closure (0 open .. 1 closed) that closes the gripper", 0.1,
             1, [](Config& c) -> double& { return c.pipeline.gestures.grip_close_closure; }));
  add(number("gestures.grip_open_closure", "", "closure below which the gripper opens", 0, 0.9,
             [](Config& c) -> double& { return c.pipeline.gestures.grip_open_closure; }));
  add(number("gestures.grip_close_min_ms", "ms", "fingers held closed this long to close the gripper", 50,
             5000, [](Config& c) -> double& { return c.pipeline.gestures.grip_close_min_ms; }));
  add(number("gestures.grip_open_min_ms", "ms", "fingers held open this long to open the gripper", 50, 5000,
             [](Config& c) -> double& { return c.pipeline.gestures.grip_open_min_ms; }));
  add(number("gestures.flick_max_ms", "ms", "a flick (altitude step) is shorter than this", 100, 2000,
             [](Config& c) -> double& { return c.pipeline.gestures.flick_max_ms; }));
  add(number("gestures.double_window_ms", "ms", "a second flick within this makes altitude down", 100, 2000,
             [](Config& c) -> double& { return c.pipeline.gestures.double_window_ms; }));

  add(number("limits.max_speed_m_s", "m/s", "no command exceeds this horizontal speed", 0.1, 15,
             [](Config& c) -> double& { return c.pipeline.arbiter.max_speed_m_s; }));
  add(number("limits.max_yaw_rate_deg_s", "deg/s", "no command exceeds this yaw rate", 1, 180,
             [](Config& c) -> double& { return c.pipeline.arbiter.max_yaw_rate_deg_s; }));
  add(number("limits.max_climb_m_s", "m/s", "climb rate limit", 0.1, 5,
             [](Config& c) -> double& { return c.pipeline.arbiter.max_climb_m_s; }));
  add(number("limits.max_descent_m_s", "m/s", "descent rate limit", 0.1, 5,
             [](Config& c) -> double& { return c.pipeline.arbiter.max_descent_m_s; }));
  add(number("limits.min_alt_m", "m", "lowest altitude target of the altitude steps", 0.2, 100,
             [](Config& c) -> double& { return c.pipeline.arbiter.min_alt_m; }));
  add(number("limits.max_alt_m", "m", "highest altitude target", 0.5, 120,
             [](Config& c) -> double& { return c.pipeline.arbiter.max_alt_m; }));

  add(number("safety.ramp_after_ms", "ms",
             "glove gap up to this changes nothing; beyond it the velocity ramps down", 0, 2000,
             [](Config& c) -> double& { return c.pipeline.arbiter.ramp_after_ms; }));
  add(number("safety.zero_after_ms", "ms",
             "glove gap this long: zero velocity, the ramp's end (sent within one 20 ms tick)", 10, 2000,
             [](Config& c) -> double& { return c.pipeline.arbiter.zero_after_ms; }));
  add(number("safety.stale_after_ms", "ms", "glove silent this long: stale, motion disabled (hover), alarm",
             50, 2000, [](Config& c) -> double& { return c.pipeline.arbiter.stale_after_ms; }));
  add(number("safety.stale_action_after_ms", "ms", "glove silent this long: hold or land", 500, 60000,
             [](Config& c) -> double& { return c.pipeline.arbiter.stale_action_after_ms; }));
  ConfigField action;
  action.path = "safety.stale_action";
  action.description = "what to do when the glove stays silent: hold or land";
  action.kind = Kind::choice;
  action.choices = {"hold", "land"};
  action.get = [](const Config& c) { return json(to_string(c.pipeline.arbiter.stale_action)); };
  action.set = [](Config& c, const json& v) {
    c.pipeline.arbiter.stale_action = v.get<std::string>() == "land" ? StaleAction::land : StaleAction::hold;
  };
  add(action);

  ConfigField thresholds;
  thresholds.path = "haptics.speed_thresholds_m_s";
  thresholds.unit = "m/s";
  thresholds.description = "horizontal ground speeds of haptic levels 1, 2, 3 (increasing)";
  thresholds.kind = Kind::number_list;
  thresholds.min = 0.1;
  thresholds.max = 20;
  thresholds.get = [](const Config& c) { return json(c.speed_thresholds()); };
  thresholds.set = [](Config& c, const json& v) {
    auto& t = c.pipeline.haptics.thresholds_m_s;
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = v.at(i).get<double>();
  };
  add(thresholds);
  add(number("haptics.hysteresis_m_s", "m/s", "a level falls back only this far below its threshold", 0, 2,
             [](Config& c) -> double& { return c.pipeline.haptics.hysteresis_m_s; }));
  add(number("haptics.min_on_ms", "ms", "a level is held at least this long", 0, 5000,
             [](Config& c) -> double& { return c.pipeline.haptics.min_on_ms; }));
  add(number(
      "haptics.geofence_margin_m", "m",
      "nearer than this to a side or the ceiling of the world's bounds warns (alarm bounds, haptic level 5)",
      0, 100, [](Config& c) -> double& { return c.pipeline.haptics.geofence.margin_m; }));

  add(number("uav.takeoff_alt_m", "m", "default takeoff altitude", 0.5, 50,
             [](Config& c) -> double& { return c.takeoff_alt_m; }));
  add(integer("session.end_silence_ms", "ms", "a recorded session ends after this much glove silence", 1000,
              3600000, [](Config& c) -> std::int64_t& { return c.session_end_silence_ms; }));
  add(integer("storage.retention_max_mb", "MB",
              "delete the oldest finished sessions while the database is larger (0 off; checked at start and "
              "after each session; read at start)",
              0, 10'000'000, [](Config& c) -> std::int64_t& { return c.retention_max_mb; }));
  add(integer("storage.retention_max_age_days", "days",
              "delete finished sessions older than this (0 off; checked at start and after each session; "
              "read at start)",
              0, 36500, [](Config& c) -> int& { return c.recorder.retention_max_age_days; }));
  return f;
}

json* lookup(json& root, const std::string& path, bool create) {
  json* node = &root;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!node->is_object()) return nullptr;
    if (!node->contains(key)) {
      if (!create) return nullptr;
      (*node)[key] = dot == std::string::npos ? json() : json::object();
    }
    node = &(*node)[key];
    if (dot == std::string::npos) return node;
    start = dot + 1;
  }
}

std::string range_text(const ConfigField& f) {
  std::ostringstream o;
  o << "[" << f.min << ", " << f.max << "]" << (f.unit.empty() ? "" : " " + f.unit);
  return o.str();
}

// Type and bounds of one value; empty when fine.
std::string check_value(const ConfigField& f, const json& v) {
  switch (f.kind) {
    case Kind::boolean:
      return v.is_boolean() ? "" : "expected true or false";
    case Kind::text:
      return v.is_string() ? "" : "expected a string";
    case Kind::choice: {
      if (!v.is_string()) return "expected a string";
      for (const auto& c : f.choices) {
        if (v.get<std::string>() == c) return "";
      }
      std::string all;
      for (const auto& c : f.choices) all += (all.empty() ? "" : ", ") + c;
      return "expected one of: " + all;
    }
    case Kind::integer:
      if (!v.is_number_integer()) return "expected a whole number";
      [[fallthrough]];
    case Kind::number: {
      if (!v.is_number()) return "expected a number";
      const double x = v.get<double>();
      if (!std::isfinite(x) || x < f.min || x > f.max) return "must be within " + range_text(f);
      return "";
    }
    case Kind::number_list: {
      if (!v.is_array() || v.size() != 3) return "expected an array of 3 numbers";
      for (const auto& e : v) {
        if (!e.is_number() || e.get<double>() < f.min || e.get<double>() > f.max) {
          return "every value must be a number within " + range_text(f);
        }
      }
      return "";
    }
  }
  return "";
}

void collect_unknown(const json& j, const std::string& prefix, ConfigErrors& errors) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string path = prefix.empty() ? it.key() : prefix + "." + it.key();
    bool known = false, is_prefix = false;
    for (const ConfigField& f : config_fields()) {
      known = known || f.path == path;
      is_prefix = is_prefix || f.path.rfind(path + ".", 0) == 0;
    }
    if (known) continue;
    if (is_prefix && it->is_object()) {
      collect_unknown(*it, path, errors);
    } else {
      errors.push_back({path, is_prefix ? "expected an object" : "unknown setting"});
    }
  }
}

void check_cross_fields(const Config& c, ConfigErrors& errors) {
  const auto& t = c.pipeline.haptics.thresholds_m_s;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (!(t[i] > t[i - 1])) {
      errors.push_back({"haptics.speed_thresholds_m_s", "thresholds must be strictly increasing"});
      break;
    }
  }
  const auto axis = [&errors](const AxisShape& a, const std::string& name) {
    if (!(a.full_scale_deg > a.deadzone_deg)) {
      errors.push_back({"mapping." + name + ".full_scale_deg", "must be larger than the deadzone"});
    }
  };
  axis(c.pipeline.mapping.forward, "forward");
  axis(c.pipeline.mapping.right, "right");
  axis(c.pipeline.mapping.yaw, "yaw");
  if (!(c.pipeline.gestures.grip_open_closure < c.pipeline.gestures.grip_close_closure)) {
    errors.push_back(
        {"gestures.grip_open_closure", "must be below gestures.grip_close_closure (hysteresis)"});
  }
  if (!(c.pipeline.arbiter.min_alt_m < c.pipeline.arbiter.max_alt_m)) {
    errors.push_back({"limits.min_alt_m", "must be below limits.max_alt_m"});
  }
  if (!(c.pipeline.arbiter.ramp_after_ms <= c.pipeline.arbiter.zero_after_ms)) {
    errors.push_back({"safety.zero_after_ms", "must not be shorter than safety.ramp_after_ms"});
  }
  if (!(c.pipeline.arbiter.zero_after_ms <= c.pipeline.arbiter.stale_after_ms)) {
    errors.push_back({"safety.stale_after_ms", "must not be shorter than safety.zero_after_ms"});
  }
  if (!(c.pipeline.arbiter.stale_after_ms < c.pipeline.arbiter.stale_action_after_ms)) {
    errors.push_back({"safety.stale_action_after_ms", "must be longer than safety.stale_after_ms"});
  }
}

// The reference pose's motion deadzones follow the mapping's, so Finger Lock and motion agree.
void derive(Config& c) {
  c.recorder.retention_max_bytes = c.retention_max_mb * 1'000'000;
  c.pipeline.reference.deadzone_tilt_deg =
      std::min(c.pipeline.mapping.forward.deadzone_deg, c.pipeline.mapping.right.deadzone_deg);
  c.pipeline.reference.deadzone_yaw_deg = c.pipeline.mapping.yaw.deadzone_deg;
  c.pipeline.wrist.robust.use_mag = c.pipeline.wrist.use_mag;
}

}  // namespace

const std::vector<ConfigField>& config_fields() {
  static const std::vector<ConfigField> fields = build_fields();
  return fields;
}

json to_json(const Config& c) {
  json j = json::object();
  for (const ConfigField& f : config_fields()) *lookup(j, f.path, true) = f.get(c);
  return j;
}

ConfigErrors apply_json(Config& c, const json& j) {
  ConfigErrors errors;
  if (!j.is_object()) return {{"", "expected a JSON object"}};
  collect_unknown(j, "", errors);
  Config next = c;
  json copy = j;
  for (const ConfigField& f : config_fields()) {
    const json* v = lookup(copy, f.path, false);
    if (v == nullptr) continue;
    if (std::string why = check_value(f, *v); !why.empty()) {
      errors.push_back({f.path, why});
      continue;
    }
    f.set(next, *v);
  }
  if (errors.empty()) check_cross_fields(next, errors);
  if (errors.empty()) {
    derive(next);
    c = next;
  }
  return errors;
}

Config default_config() {
  Config c;
  c.pipeline.wrist.madgwick.init_from_first_sample = true;
  derive(c);
  return c;
}

Config load_config_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("config: cannot read " + path);
  std::stringstream text;
  text << in.rdbuf();
  json j;
  try {
    j = json::parse(text.str());
  } catch (const json::exception& e) {
    // parse_error, and out_of_range for a number beyond a double (1e999): both a refused file.
    throw std::runtime_error("config: " + path + ": " + e.what());
  }
  Config c = default_config();
  const ConfigErrors errors = apply_json(c, j);
  if (!errors.empty()) {
    std::string msg = "config: " + path + ":";
    for (const ConfigError& e : errors) msg += "\n  " + e.field + ": " + e.message;
    throw std::runtime_error(msg);
  }
  return c;
}

std::string config_markdown() {
  std::ostringstream o;
  o << "| setting | unit | range | default | meaning |\n|---|---|---|---|---|\n";
  const Config d = default_config();
  for (const ConfigField& f : config_fields()) {
    std::string range;
    if (f.kind == Kind::number || f.kind == Kind::integer || f.kind == Kind::number_list)
      range = range_text(f);
    if (f.kind == Kind::choice) {
      for (const auto& ch : f.choices) range += (range.empty() ? "" : " | ") + ch;
    }
    if (f.kind == Kind::boolean) range = "true | false";
    o << "| `" << f.path << "` | " << f.unit << " | " << range << " | `" << f.get(d).dump() << "` | "
      << f.description << " |\n";
  }
  return o.str();
}

nlohmann::json geofence_to_json(const GeofenceParams& g) {
  const auto v = [](const Vec3& p) { return nlohmann::json::array({p.x, p.y, p.z}); };
  return {{"enabled", g.enabled},
          {"min_ned_m", v(g.min_ned_m)},
          {"max_ned_m", v(g.max_ned_m)},
          {"margin_m", g.margin_m}};
}

GeofenceParams geofence_from_json(const nlohmann::json& j) {
  const auto fail = [](const std::string& what) { throw std::runtime_error("geofence: " + what); };
  if (!j.is_object()) fail("not an object");
  const auto vec = [&](const char* key) {
    const auto it = j.find(key);
    if (it == j.end() || !it->is_array() || it->size() != 3)
      fail(std::string(key) + ": expected [north, east, down]");
    Vec3 p;
    double* out[] = {&p.x, &p.y, &p.z};
    for (std::size_t i = 0; i < 3; ++i) {
      if (!(*it)[i].is_number()) fail(std::string(key) + ": expected numbers");
      *out[i] = (*it)[i].get<double>();
    }
    return p;
  };
  GeofenceParams g;
  const auto enabled = j.find("enabled");
  const auto margin = j.find("margin_m");
  if (enabled == j.end() || !enabled->is_boolean()) fail("enabled: expected true or false");
  if (margin == j.end() || !margin->is_number() || margin->get<double>() < 0)
    fail("margin_m: expected a number >= 0");
  g.enabled = enabled->get<bool>();
  g.min_ned_m = vec("min_ned_m");
  g.max_ned_m = vec("max_ned_m");
  g.margin_m = margin->get<double>();
  return g;
}

}  // namespace g2u::app
