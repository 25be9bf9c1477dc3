// The calibration wizard (GET/POST /api/calibration): timed steps that collect glove samples and
// hand them to the calibration solvers; results become the operator's profile when saved.
//
// Driven by the engine on its loop with the console time passed in; no clock, no I/O.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "g2u/calibration.hpp"
#include "g2u/calibration_solvers.hpp"
#include "g2u/pipeline.hpp"

namespace g2u::app {

class CalibrationWizard {
 public:
  enum class Status { pending, running, done, refused };
  struct Step {
    std::string id;  ///< gyro_bias, neutral_pose, magnetometer, fingers_open, fingers_closed
    std::string title;
    std::string instruction;
    double duration_s = 0.0;
    bool required = true;
    Status status = Status::pending;
    double progress = 0.0;  ///< 0..1 while running
    double quality = 0.0;   ///< solver quality figure when done (unit in quality_unit)
    std::string quality_unit;
    std::string reason;  ///< refusal reason code
    std::string detail;  ///< refusal or result detail for the operator
  };
  struct Refusal {
    int status = 409;
    std::string code;
    std::string message;
  };

  explicit CalibrationWizard(const PipelineParams& params);

  /// Starts (or restarts) a step; a refusal when the id is unknown or another step runs.
  std::optional<Refusal> start(const std::string& step_id, TimeUs now_us);
  void on_frame(const Pipeline::FrameOutput& out, TimeUs now_us);
  /// Advances timing: finishes a step whose duration passed and emits progress events.
  void on_tick(TimeUs now_us);

  /// Every required step done.
  bool complete() const;
  std::string missing_steps() const;
  /// The calibration the finished steps produce, on top of `base`.
  GloveCalibration result(const GloveCalibration& base) const;
  /// Starts over (after a save, or for another operator).
  void clear();

  nlohmann::json to_json() const;
  /// Calibration events (step progress, done, refused) since the last call, as event fields.
  std::vector<nlohmann::json> take_events();
  const std::vector<Step>& steps() const { return steps_; }

 private:
  void finish(Step& step);
  void solve_gyro_bias(Step& step);
  void solve_neutral(Step& step);
  void solve_mag(Step& step);
  void solve_fingers(Step& step);
  void emit(const Step& step);
  Step* find(const std::string& id);

  std::vector<Step> steps_;
  int running_ = -1;
  TimeUs started_us_ = 0;
  TimeUs last_progress_us_ = 0;
  std::vector<nlohmann::json> events_;
  // Samples of the running step.
  std::array<std::vector<ImuSample>, kImuCount> imu_samples_;
  std::vector<Quat> orientations_;
  std::vector<Vec3> mag_;
  std::array<std::vector<double>, kFingerCount> flex_;
  std::array<bool, kImuCount> present_{};
  // Results.
  std::array<std::optional<Vec3>, kImuCount> gyro_bias_;
  std::optional<Quat> neutral_;
  std::optional<MagCalibration> mag_result_;
  std::array<std::vector<double>, kFingerCount> open_flex_;
  std::array<std::optional<FingerRange>, kFingerCount> ranges_;
};

/// Profile JSON (the calibration of one operator) <-> GloveCalibration.
nlohmann::json calibration_to_json(const GloveCalibration& c);
/// Throws std::runtime_error naming the field at fault.
GloveCalibration calibration_from_json(const nlohmann::json& j);

}  // namespace g2u::app
