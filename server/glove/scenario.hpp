// Scenarios: a timeline of hand-pose keyframes (JSON, data/scenarios/*.json) interpolated
// smoothly, plus tremor, finger wiggle and sensor settings. Loading errors name the file, the line
// (syntax errors) and the field path (schema errors, e.g. "keyframes[3].pitch_deg").
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "g2u/math.hpp"
#include "g2u/types.hpp"
#include "glove/hand_motion.hpp"
#include "glove/synthetic_imu.hpp"

namespace g2u::glove {

/// A scenario that cannot be found or read; what() is the whole user-facing message.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One hand pose on the timeline. Angles: intrinsic yaw-pitch-roll of the hand frame in ENU
/// (yaw 0 = fingertips east, + = counter-clockwise seen from above, i.e. yaw left; pitch + =
/// fingertips down; roll + = right side down). A field omitted in a keyframe holds its previous value.
struct Keyframe {
  double t_s = 0.0;
  double roll_deg = 0.0;
  double pitch_deg = 0.0;
  double yaw_deg = 0.0;
  std::array<double, kFingerCount> flex_deg{};  ///< thumb..little, + = closing
  Vec3 pos_m;                                   ///< hand position, ENU, m
  bool button = false;                          ///< Reset-pose button held
};

/// A small sinusoidal motion added on top of the keyframes.
struct Oscillation {
  double amplitude_deg = 0.0;  ///< peak amplitude, deg (0 = off)
  double frequency_hz = 0.0;   ///< centre frequency, Hz
};

struct ScenarioSpec {
  std::string name;                 ///< file stem, or "name" in the file
  std::string description;          ///< one line, shown by --list
  std::string source;               ///< file it came from
  std::vector<Keyframe> keyframes;  ///< at least one, strictly increasing t_s
  bool smooth = true;               ///< "interpolation": "smooth" (zero velocity at keyframes) or "linear"
  bool loop = false;                ///< repeat the timeline forever
  double duration_s = 0.0;          ///< timeline length (default: the last keyframe's t_s)
  Oscillation tremor{};             ///< wrist tremor (physiological: ~0.2 deg at 8-12 Hz)
  Oscillation finger_wiggle{};      ///< independent per-finger flex oscillation
  ImuErrorParams sensor{};          ///< sensor error model ("sensor" object overrides the defaults)
  bool mag_on_fingers = false;      ///< read the finger magnetometers too (default wrist only)
  std::vector<MagDisturbance> mag_disturbances;  ///< scripted magnetic disturbances
};

/// Parses a scenario document. source names it in messages. Throws ScenarioError.
ScenarioSpec parse_scenario(const std::string& text, const std::string& source);
/// Reads and parses a file. Throws ScenarioError (unreadable file, syntax, schema).
ScenarioSpec load_scenario_file(const std::string& path);

/// The built-in scenario directory (data/scenarios of the source tree this binary was built from).
std::string default_scenario_dir();
/// NAME (looked up as DIR/NAME.json) or a path to a file (contains '/' or ends in .json). Throws
/// ScenarioError naming the known scenarios when NAME is unknown.
std::string resolve_scenario(const std::string& name_or_path, const std::string& dir);

struct ScenarioInfo {
  std::string name;
  std::string description;  ///< or the load error
  bool ok = true;
};
/// Every *.json in dir, sorted by name.
std::vector<ScenarioInfo> list_scenarios(const std::string& dir);

/// The hand motion of a scenario: keyframes interpolated, plus tremor and wiggle whose phases come
/// from the seed. Pure: at(t) depends on t only.
class Scenario final : public HandMotion {
 public:
  Scenario(ScenarioSpec spec, std::uint64_t seed);
  HandState at(double t_s) const override;
  /// Timeline length, s; 0 when the scenario loops (unbounded).
  double duration_s() const override { return spec_.loop ? 0.0 : spec_.duration_s; }
  const ScenarioSpec& spec() const { return spec_; }

  /// Replaces the keyframes (a --script timeline on top of a scenario's settings).
  void set_keyframes(std::vector<Keyframe> k, double duration_s);

 private:
  Keyframe pose_at(double t_s) const;
  ScenarioSpec spec_;
  std::array<double, 6> tremor_phase_{};  ///< two components per axis
  std::array<double, kFingerCount> wiggle_phase_{};
  std::array<double, kFingerCount> wiggle_freq_scale_{};
};

}  // namespace g2u::glove
