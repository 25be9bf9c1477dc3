// Scenario loading (nlohmann-json, with line and field-path messages) and interpolation.
#include "glove/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/text_position.hpp"

#include "glove/det_rng.hpp"

#ifndef G2U_SCENARIO_DIR
#define G2U_SCENARIO_DIR "data/scenarios"
#endif

namespace g2u::glove {
namespace {

using nlohmann::json;

/// Walks the document with a field path for messages.
class Schema {
 public:
  explicit Schema(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw ScenarioError(source_ + ": " + (path.empty() ? std::string("document") : path) + ": " + what);
  }

  void only_keys(const json& obj, const std::string& path, std::initializer_list<const char*> keys) const {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      const std::string& k = it.key();
      if (!k.empty() && k[0] == '_') continue;  // "_comment" and friends
      bool known = false;
      for (const char* key : keys) known = known || k == key;
      if (!known) fail(join(path, k), "unknown field");
    }
  }

  double number(const json& obj, const std::string& path, const char* key, double fallback, double lo,
                double hi) const {
    const auto it = obj.find(key);
    if (it == obj.end()) return fallback;
    return number_value(*it, join(path, key), lo, hi);
  }

  double number_value(const json& v, const std::string& path, double lo, double hi) const {
    if (!v.is_number()) fail(path, std::string("expected a number, got ") + v.type_name());
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < lo || x > hi) {
      std::ostringstream os;
      os << "value " << x << " outside [" << lo << ", " << hi << "]";
      fail(path, os.str());
    }
    return x;
  }

  bool boolean(const json& obj, const std::string& path, const char* key, bool fallback) const {
    const auto it = obj.find(key);
    if (it == obj.end()) return fallback;
    if (!it->is_boolean())
      fail(join(path, key), std::string("expected true or false, got ") + it->type_name());
    return it->get<bool>();
  }

  std::string string(const json& obj, const std::string& path, const char* key,
                     const std::string& fallback) const {
    const auto it = obj.find(key);
    if (it == obj.end()) return fallback;
    if (!it->is_string()) fail(join(path, key), std::string("expected a string, got ") + it->type_name());
    return it->get<std::string>();
  }

  const json& object(const json& v, const std::string& path) const {
    if (!v.is_object()) fail(path, std::string("expected an object, got ") + v.type_name());
    return v;
  }

  Vec3 vec3(const json& v, const std::string& path, double limit) const {
    if (!v.is_array() || v.size() != 3) fail(path, "expected an array of 3 numbers");
    return {number_value(v[0], path + "[0]", -limit, limit), number_value(v[1], path + "[1]", -limit, limit),
            number_value(v[2], path + "[2]", -limit, limit)};
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  static std::string index(const std::string& path, std::size_t i) {
    return path + "[" + std::to_string(i) + "]";
  }

 private:
  std::string source_;
};

Oscillation parse_oscillation(const Schema& s, const json& root, const char* key) {
  Oscillation o;
  const auto it = root.find(key);
  if (it == root.end()) return o;
  const json& obj = s.object(*it, key);
  s.only_keys(obj, key, {"amplitude_deg", "frequency_hz"});
  o.amplitude_deg = s.number(obj, key, "amplitude_deg", 0.0, 0.0, 45.0);
  o.frequency_hz = s.number(obj, key, "frequency_hz", 1.0, 0.0, 50.0);
  return o;
}

struct SensorField {
  const char* key;
  double ImuErrorParams::*member;
  double lo, hi;
};
constexpr SensorField kSensorFields[] = {
    {"noise_scale", &ImuErrorParams::noise_scale, 0.0, 100.0},
    {"gyr_bias_sigma_dps", &ImuErrorParams::gyr_bias_sigma_dps, 0.0, 50.0},
    {"gyr_bias_walk_dps_rts", &ImuErrorParams::gyr_bias_walk_dps_rts, 0.0, 10.0},
    {"gyr_scale_sigma", &ImuErrorParams::gyr_scale_sigma, 0.0, 0.5},
    {"gyr_full_scale_dps", &ImuErrorParams::gyr_full_scale_dps, 250.0, 2000.0},
    {"acc_bias_sigma_g", &ImuErrorParams::acc_bias_sigma_g, 0.0, 1.0},
    {"acc_bias_walk_g_rts", &ImuErrorParams::acc_bias_walk_g_rts, 0.0, 1.0},
    {"acc_scale_sigma", &ImuErrorParams::acc_scale_sigma, 0.0, 0.5},
    {"acc_full_scale_g", &ImuErrorParams::acc_full_scale_g, 2.0, 16.0},
    {"mag_noise_uT", &ImuErrorParams::mag_noise_uT, 0.0, 100.0},
    {"mag_hard_iron_sigma_uT", &ImuErrorParams::mag_hard_iron_sigma_uT, 0.0, 500.0},
    {"mag_scale_sigma", &ImuErrorParams::mag_scale_sigma, 0.0, 0.5},
    {"spike_rate_hz", &ImuErrorParams::spike_rate_hz, 0.0, 100.0},
    {"mag_disturbance_per_min", &ImuErrorParams::mag_disturbance_per_min, 0.0, 60.0},
    {"mag_disturbance_min_uT", &ImuErrorParams::mag_disturbance_min_uT, 0.0, 1000.0},
    {"mag_disturbance_max_uT", &ImuErrorParams::mag_disturbance_max_uT, 0.0, 1000.0},
};

void parse_sensor(const Schema& s, const json& root, ScenarioSpec& spec) {
  const auto it = root.find("sensor");
  if (it == root.end()) return;
  const json& obj = s.object(*it, "sensor");
  for (auto f = obj.begin(); f != obj.end(); ++f) {
    const std::string& k = f.key();
    if (!k.empty() && k[0] == '_') continue;
    if (k == "quantise") {
      spec.sensor.quantise = s.boolean(obj, "sensor", "quantise", true);
      continue;
    }
    if (k == "mag_on_fingers") {
      spec.mag_on_fingers = s.boolean(obj, "sensor", "mag_on_fingers", false);
      continue;
    }
    bool known = false;
    for (const SensorField& sf : kSensorFields) {
      if (k != sf.key) continue;
      spec.sensor.*sf.member = s.number_value(*f, "sensor." + k, sf.lo, sf.hi);
      known = true;
    }
    if (!known) s.fail("sensor." + k, "unknown field");
  }
}

void parse_fingers(const Schema& s, const json& v, const std::string& path, Keyframe& k) {
  const json& obj = s.object(v, path);
  if (const auto all = obj.find("all"); all != obj.end()) {
    const double x = s.number_value(*all, path + ".all", -30.0, 120.0);
    k.flex_deg.fill(x);
  }
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    if (it.key() == "all" || (!it.key().empty() && it.key()[0] == '_')) continue;
    int finger = -1;
    for (int i = 0; i < kFingerCount; ++i) {
      if (it.key() == kImuNames[static_cast<std::size_t>(i + 1)]) finger = i;
    }
    if (finger < 0)
      s.fail(path + "." + it.key(), "unknown finger (thumb, index, middle, ring, little or all)");
    k.flex_deg[static_cast<std::size_t>(finger)] = s.number_value(*it, path + "." + it.key(), -30.0, 120.0);
  }
}

void parse_keyframes(const Schema& s, const json& root, ScenarioSpec& spec) {
  const auto it = root.find("keyframes");
  if (it == root.end()) s.fail("keyframes", "missing (an array of at least one keyframe)");
  if (!it->is_array() || it->empty()) s.fail("keyframes", "expected a non-empty array");
  Keyframe prev;
  for (std::size_t i = 0; i < it->size(); ++i) {
    const std::string path = Schema::index("keyframes", i);
    const json& kf = s.object((*it)[i], path);
    s.only_keys(kf, path, {"t_s", "roll_deg", "pitch_deg", "yaw_deg", "fingers", "pos_m", "button"});
    if (kf.find("t_s") == kf.end()) s.fail(path + ".t_s", "missing");
    Keyframe k = prev;  // omitted fields hold their previous value
    k.t_s = s.number(kf, path, "t_s", 0.0, 0.0, 1e6);
    if (i > 0 && k.t_s <= prev.t_s) s.fail(path + ".t_s", "must be greater than the previous keyframe's");
    k.roll_deg = s.number(kf, path, "roll_deg", prev.roll_deg, -180.0, 180.0);
    k.pitch_deg = s.number(kf, path, "pitch_deg", prev.pitch_deg, -85.0, 85.0);
    k.yaw_deg = s.number(kf, path, "yaw_deg", prev.yaw_deg, -1080.0, 1080.0);
    if (const auto f = kf.find("fingers"); f != kf.end()) parse_fingers(s, *f, path + ".fingers", k);
    if (const auto p = kf.find("pos_m"); p != kf.end()) k.pos_m = s.vec3(*p, path + ".pos_m", 100.0);
    k.button = s.boolean(kf, path, "button", prev.button);
    spec.keyframes.push_back(k);
    prev = k;
  }
}

void parse_disturbances(const Schema& s, const json& root, ScenarioSpec& spec) {
  const auto it = root.find("mag_disturbances");
  if (it == root.end()) return;
  if (!it->is_array()) s.fail("mag_disturbances", "expected an array");
  for (std::size_t i = 0; i < it->size(); ++i) {
    const std::string path = Schema::index("mag_disturbances", i);
    const json& d = s.object((*it)[i], path);
    s.only_keys(d, path, {"t_s", "duration_s", "field_uT"});
    MagDisturbance m;
    m.t_s = s.number(d, path, "t_s", 0.0, 0.0, 1e6);
    m.duration_s = s.number(d, path, "duration_s", 2.0, 0.01, 1e4);
    const auto f = d.find("field_uT");
    if (f == d.end()) s.fail(path + ".field_uT", "missing");
    m.field_uT = s.vec3(*f, path + ".field_uT", 1000.0);
    spec.mag_disturbances.push_back(m);
  }
}

std::string stem_of(const std::string& source) { return std::filesystem::path(source).stem().string(); }

}  // namespace

ScenarioSpec parse_scenario(const std::string& text, const std::string& source) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    // nlohmann reports the byte just past the fault (1-based): point at the last byte read.
    const std::size_t byte = e.byte > 0 ? e.byte - 1 : 0;
    const auto [line, col] = line_col(text, byte);
    std::string what = e.what();
    const auto cut = what.find(": ", what.find("parse error"));
    if (cut != std::string::npos) what = what.substr(cut + 2);
    throw ScenarioError(source + ":" + std::to_string(line) + ":" + std::to_string(col) +
                        ": invalid JSON: " + what);
  } catch (const json::exception& e) {
    // A number beyond a double (1e999) is out_of_range 406, not a parse_error: refused the same way.
    throw ScenarioError(source + ": invalid JSON: " + e.what());
  }
  const Schema s(source);
  s.object(root, "");
  s.only_keys(root, "",
              {"name", "description", "loop", "interpolation", "duration_s", "tremor", "finger_wiggle",
               "sensor", "mag_disturbances", "keyframes"});
  ScenarioSpec spec;
  spec.source = source;
  spec.name = s.string(root, "", "name", stem_of(source));
  spec.description = s.string(root, "", "description", "");
  spec.loop = s.boolean(root, "", "loop", false);
  const std::string interp = s.string(root, "", "interpolation", "smooth");
  if (interp != "smooth" && interp != "linear") s.fail("interpolation", "expected \"smooth\" or \"linear\"");
  spec.smooth = interp == "smooth";
  spec.tremor = parse_oscillation(s, root, "tremor");
  spec.finger_wiggle = parse_oscillation(s, root, "finger_wiggle");
  parse_sensor(s, root, spec);
  parse_disturbances(s, root, spec);
  parse_keyframes(s, root, spec);
  const double last = spec.keyframes.back().t_s;
  spec.duration_s = s.number(root, "", "duration_s", last, 0.0, 1e6);
  if (spec.duration_s < last) s.fail("duration_s", "shorter than the last keyframe");
  if (spec.loop && spec.duration_s <= 0.0) s.fail("duration_s", "a looping scenario needs a duration > 0");
  return spec;
}

ScenarioSpec load_scenario_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path + ": cannot open scenario file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_scenario(ss.str(), path);
}

std::string default_scenario_dir() { return G2U_SCENARIO_DIR; }

std::string resolve_scenario(const std::string& name_or_path, const std::string& dir) {
  namespace fs = std::filesystem;
  const bool looks_like_path =
      name_or_path.find('/') != std::string::npos ||
      (name_or_path.size() > 5 && name_or_path.substr(name_or_path.size() - 5) == ".json");
  if (looks_like_path) {
    if (!fs::is_regular_file(name_or_path)) throw ScenarioError(name_or_path + ": no such scenario file");
    return name_or_path;
  }
  const fs::path p = fs::path(dir) / (name_or_path + ".json");
  if (fs::is_regular_file(p)) return p.string();
  std::string known;
  for (const ScenarioInfo& i : list_scenarios(dir)) {
    if (!known.empty()) known += ", ";
    known += i.name;
  }
  throw ScenarioError("unknown scenario '" + name_or_path + "' (known in " + dir + ": " +
                      (known.empty() ? "none" : known) + "; or give a path to a .json file)");
}

std::vector<ScenarioInfo> list_scenarios(const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<ScenarioInfo> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file() || e.path().extension() != ".json") continue;
    ScenarioInfo info;
    info.name = e.path().stem().string();
    try {
      info.description = load_scenario_file(e.path().string()).description;
    } catch (const ScenarioError& err) {
      info.ok = false;
      info.description = err.what();
    }
    out.push_back(info);
  }
  std::sort(out.begin(), out.end(),
            [](const ScenarioInfo& a, const ScenarioInfo& b) { return a.name < b.name; });
  return out;
}

Scenario::Scenario(ScenarioSpec spec, std::uint64_t seed) : spec_(std::move(spec)) {
  DetRng rng(DetRng::derive(seed, 10));
  for (double& p : tremor_phase_) p = rng.uniform(0.0, 2.0 * kPi);
  for (double& p : wiggle_phase_) p = rng.uniform(0.0, 2.0 * kPi);
  for (double& f : wiggle_freq_scale_) f = rng.uniform(0.8, 1.25);
}

void Scenario::set_keyframes(std::vector<Keyframe> k, double duration_s) {
  if (k.empty()) return;
  spec_.keyframes = std::move(k);
  spec_.duration_s = std::max(duration_s, spec_.keyframes.back().t_s);
}

Keyframe Scenario::pose_at(double t_s) const {
  const std::vector<Keyframe>& k = spec_.keyframes;
  if (spec_.loop && spec_.duration_s > 0.0) {
    t_s = std::fmod(t_s, spec_.duration_s);
    if (t_s < 0.0) t_s += spec_.duration_s;
  }
  if (t_s <= k.front().t_s) return k.front();
  if (t_s >= k.back().t_s) return k.back();
  const auto hi =
      std::upper_bound(k.begin(), k.end(), t_s, [](double t, const Keyframe& f) { return t < f.t_s; });
  const Keyframe& b = *hi;
  const Keyframe& a = *(hi - 1);
  double u = (t_s - a.t_s) / (b.t_s - a.t_s);
  if (spec_.smooth) u = u * u * (3.0 - 2.0 * u);
  const auto mix = [u](double x, double y) { return x + (y - x) * u; };
  Keyframe p;
  p.t_s = t_s;
  p.roll_deg = mix(a.roll_deg, b.roll_deg);
  p.pitch_deg = mix(a.pitch_deg, b.pitch_deg);
  p.yaw_deg = mix(a.yaw_deg, b.yaw_deg);
  for (std::size_t i = 0; i < p.flex_deg.size(); ++i) p.flex_deg[i] = mix(a.flex_deg[i], b.flex_deg[i]);
  p.pos_m = a.pos_m + (b.pos_m - a.pos_m) * u;
  p.button = a.button;  // a button holds its level until the next keyframe
  return p;
}

HandState Scenario::at(double t_s) const {
  const Keyframe p = pose_at(t_s);
  double roll = p.roll_deg, pitch = p.pitch_deg, yaw = p.yaw_deg;
  const Oscillation& tr = spec_.tremor;
  if (tr.amplitude_deg > 0.0 && tr.frequency_hz > 0.0) {
    // Two close frequencies per axis: an irregular, band-limited tremor.
    double* axes[3] = {&roll, &pitch, &yaw};
    for (std::size_t a = 0; a < 3; ++a) {
      const double f1 = tr.frequency_hz * (0.93 + 0.04 * static_cast<double>(a));
      const double f2 = tr.frequency_hz * (1.07 - 0.03 * static_cast<double>(a));
      *axes[a] += 0.5 * tr.amplitude_deg *
                  (std::sin(2.0 * kPi * f1 * t_s + tremor_phase_[2 * a]) +
                   std::sin(2.0 * kPi * f2 * t_s + tremor_phase_[2 * a + 1]));
    }
  }
  HandState h;
  h.wrist_q = from_euler({roll * kDegToRad, pitch * kDegToRad, yaw * kDegToRad});
  h.flex_deg = p.flex_deg;
  const Oscillation& w = spec_.finger_wiggle;
  if (w.amplitude_deg > 0.0 && w.frequency_hz > 0.0) {
    for (std::size_t i = 0; i < h.flex_deg.size(); ++i) {
      h.flex_deg[i] += w.amplitude_deg *
                       std::sin(2.0 * kPi * w.frequency_hz * wiggle_freq_scale_[i] * t_s + wiggle_phase_[i]);
    }
  }
  h.pos_m = p.pos_m;
  h.button = p.button;
  return h;
}

}  // namespace g2u::glove
