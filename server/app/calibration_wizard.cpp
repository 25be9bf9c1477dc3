// The calibration wizard: timed sample collection and the calibration solvers.
#include "app/calibration_wizard.hpp"

#include <cmath>
#include <stdexcept>

namespace g2u::app {

using nlohmann::json;

namespace {

const char* to_string(CalibrationWizard::Status s) {
  switch (s) {
    case CalibrationWizard::Status::pending:
      return "pending";
    case CalibrationWizard::Status::running:
      return "running";
    case CalibrationWizard::Status::done:
      return "done";
    case CalibrationWizard::Status::refused:
      return "refused";
  }
  return "pending";
}

constexpr TimeUs kProgressPeriodUs = 200'000;  // progress events at 5 Hz

}  // namespace

CalibrationWizard::CalibrationWizard(const PipelineParams& params) {
  (void)params;
  clear();
}

void CalibrationWizard::clear() {
  const auto step = [](std::string id, std::string title, std::string instruction, double duration_s,
                       bool required) {
    Step s;
    s.id = std::move(id);
    s.title = std::move(title);
    s.instruction = std::move(instruction);
    s.duration_s = duration_s;
    s.required = required;
    return s;
  };
  steps_ = {
      step("gyro_bias", "Hold still",
           "Rest the hand flat on the table, palm down, and keep it completely still.", 3.0, true),
      step("neutral_pose", "Neutral pose",
           "Hold the hand in your relaxed flying pose: flat, fingers open, pointing ahead. Keep it there.",
           2.0, true),
      step("magnetometer", "Turn the hand",
           "Slowly turn the hand in every direction (figure eights, palm up and down). Skip indoors near "
           "steel.",
           20.0, false),
      step("fingers_open", "Fingers open", "Open the hand fully and hold it open.", 2.0, true),
      step("fingers_closed", "Fingers closed", "Close the fingers into a loose fist and hold.", 2.0, true),
  };
  running_ = -1;
  gyro_bias_ = {};
  neutral_.reset();
  mag_result_.reset();
  open_flex_ = {};
  ranges_ = {};
}

CalibrationWizard::Step* CalibrationWizard::find(const std::string& id) {
  for (Step& s : steps_) {
    if (s.id == id) return &s;
  }
  return nullptr;
}

std::optional<CalibrationWizard::Refusal> CalibrationWizard::start(const std::string& step_id,
                                                                   TimeUs now_us) {
  Step* step = find(step_id);
  if (step == nullptr) {
    std::string ids;
    for (const Step& s : steps_) ids += (ids.empty() ? "" : ", ") + s.id;
    return Refusal{404, "unknown_step", "no calibration step '" + step_id + "' (steps: " + ids + ")"};
  }
  if (running_ >= 0 && steps_[static_cast<std::size_t>(running_)].id != step_id) {
    return Refusal{409, "step_running",
                   "step '" + steps_[static_cast<std::size_t>(running_)].id + "' is running"};
  }
  if (step_id == "fingers_closed" && find("fingers_open")->status != Status::done) {
    return Refusal{409, "needs_fingers_open", "calibrate the open hand first (fingers_open)"};
  }
  running_ = static_cast<int>(step - steps_.data());
  started_us_ = now_us;
  last_progress_us_ = now_us;
  step->status = Status::running;
  step->progress = 0.0;
  step->reason.clear();
  step->detail.clear();
  for (auto& v : imu_samples_) v.clear();
  orientations_.clear();
  mag_.clear();
  for (auto& v : flex_) v.clear();
  present_ = {};
  emit(*step);
  return std::nullopt;
}

void CalibrationWizard::on_frame(const Pipeline::FrameOutput& out, TimeUs now_us) {
  (void)now_us;
  if (running_ < 0) return;
  for (int i = 0; i < kImuCount; ++i) {
    if (!out.filtered.has(static_cast<ImuId>(i))) continue;
    present_[static_cast<std::size_t>(i)] = true;
    imu_samples_[static_cast<std::size_t>(i)].push_back(out.filtered.imu[static_cast<std::size_t>(i)]);
  }
  orientations_.push_back(out.pose.wrist_q);
  const ImuSample& w = out.calibrated.imu[0];
  if (w.has_mag) mag_.push_back(out.filtered.imu[0].mag_uT);
  for (int f = 0; f < kFingerCount; ++f) {
    const FingerState& fs = out.pose.fingers[static_cast<std::size_t>(f)];
    if (fs.present) flex_[static_cast<std::size_t>(f)].push_back(fs.flex_deg);
  }
}

void CalibrationWizard::on_tick(TimeUs now_us) {
  if (running_ < 0) return;
  Step& step = steps_[static_cast<std::size_t>(running_)];
  const double elapsed_s = static_cast<double>(now_us - started_us_) * 1e-6;
  step.progress = std::min(1.0, elapsed_s / step.duration_s);
  if (elapsed_s >= step.duration_s) {
    running_ = -1;
    finish(step);
    emit(step);
    return;
  }
  if (now_us - last_progress_us_ >= kProgressPeriodUs) {
    last_progress_us_ = now_us;
    emit(step);
  }
}

void CalibrationWizard::finish(Step& step) {
  step.progress = 1.0;
  if (step.id == "gyro_bias")
    solve_gyro_bias(step);
  else if (step.id == "neutral_pose")
    solve_neutral(step);
  else if (step.id == "magnetometer")
    solve_mag(step);
  else
    solve_fingers(step);
}

template <class T>
static void report(CalibrationWizard::Step& step, const SolveResult<T>& r, const std::string& unit) {
  step.status = r.ok ? CalibrationWizard::Status::done : CalibrationWizard::Status::refused;
  step.quality = r.quality;
  step.quality_unit = unit;
  step.reason = r.reason;
  step.detail = r.detail;
}

void CalibrationWizard::solve_gyro_bias(Step& step) {
  std::array<std::optional<Vec3>, kImuCount> found{};
  double worst = 0.0;
  for (int i = 0; i < kImuCount; ++i) {
    if (!present_[static_cast<std::size_t>(i)]) continue;
    const auto& samples = imu_samples_[static_cast<std::size_t>(i)];
    GyroBiasParams gp;  // the solver's low-pass and rotation integral need the frame rate
    if (samples.size() > 1 && step.duration_s > 0.0)
      gp.sample_rate_hz = static_cast<double>(samples.size()) / step.duration_s;
    const auto r = g2u::solve_gyro_bias(samples, gp);
    if (!r.ok) {
      report(step, r, "deg/s");
      step.detail = std::string(kImuNames[static_cast<std::size_t>(i)]) + ": " + r.detail;
      return;
    }
    found[static_cast<std::size_t>(i)] = r.value;
    worst = std::max(worst, r.quality);
  }
  if (!present_[0]) {
    step.status = Status::refused;
    step.reason = "no_data";
    step.detail = "no glove frames arrived during the step";
    return;
  }
  gyro_bias_ = found;
  step.status = Status::done;
  step.quality = worst;
  step.quality_unit = "deg/s";
  step.reason.clear();
  step.detail = "residual gyro noise (worst IMU)";
}

void CalibrationWizard::solve_neutral(Step& step) {
  const auto r = g2u::solve_neutral_pose(orientations_);
  report(step, r, "deg");
  if (r.ok) neutral_ = r.value;
}

void CalibrationWizard::solve_mag(Step& step) {
  if (mag_.empty()) {
    step.status = Status::refused;
    step.reason = "no_magnetometer";
    step.detail = "this glove sends no magnetometer data: use the 6-axis mode (wrist.use_mag false)";
    return;
  }
  const auto r = g2u::solve_mag_ellipsoid(mag_);
  report(step, r, "uT");
  if (r.ok) mag_result_ = r.value;
}

void CalibrationWizard::solve_fingers(Step& step) {
  if (step.id == "fingers_open") {
    bool any = false;
    for (int f = 0; f < kFingerCount; ++f) {
      open_flex_[static_cast<std::size_t>(f)] = flex_[static_cast<std::size_t>(f)];
      any = any || !flex_[static_cast<std::size_t>(f)].empty();
    }
    step.status = any ? Status::done : Status::refused;
    step.reason = any ? "" : "no_fingers";
    step.detail = any ? "open pose recorded" : "no finger IMU reported during the step";
    return;
  }
  double worst_range = 1e9;
  bool any = false;
  for (int f = 0; f < kFingerCount; ++f) {
    const auto& open = open_flex_[static_cast<std::size_t>(f)];
    const auto& closed = flex_[static_cast<std::size_t>(f)];
    if (open.empty() || closed.empty()) continue;
    const auto r = g2u::solve_finger_range(open, closed);
    if (!r.ok) {
      report(step, r, "deg");
      step.detail = std::string(kImuNames[static_cast<std::size_t>(f + 1)]) + ": " + r.detail;
      return;
    }
    ranges_[static_cast<std::size_t>(f)] = r.value;
    worst_range = std::min(worst_range, r.value.flex_closed_deg - r.value.flex_open_deg);
    any = true;
  }
  step.status = any ? Status::done : Status::refused;
  step.reason = any ? "" : "no_fingers";
  step.quality = any ? worst_range : 0.0;
  step.quality_unit = "deg";
  step.detail = any ? "smallest open-to-closed range" : "no finger IMU reported in both poses";
}

bool CalibrationWizard::complete() const { return missing_steps().empty(); }

std::string CalibrationWizard::missing_steps() const {
  std::string missing;
  for (const Step& s : steps_) {
    if (s.required && s.status != Status::done) missing += (missing.empty() ? "" : ", ") + s.id;
  }
  return missing;
}

GloveCalibration CalibrationWizard::result(const GloveCalibration& base) const {
  GloveCalibration c = base;
  for (int i = 0; i < kImuCount; ++i) {
    if (gyro_bias_[static_cast<std::size_t>(i)])
      c.imu[static_cast<std::size_t>(i)].gyro_bias_deg_s = *gyro_bias_[static_cast<std::size_t>(i)];
  }
  if (neutral_) c.neutral = {*neutral_, true};
  if (mag_result_) {
    c.imu[0].mag_hard_iron_uT = mag_result_->hard_iron_uT;
    c.imu[0].mag_soft_iron = mag_result_->soft_iron;
  }
  for (int f = 0; f < kFingerCount; ++f) {
    if (ranges_[static_cast<std::size_t>(f)])
      c.fingers[static_cast<std::size_t>(f)] = *ranges_[static_cast<std::size_t>(f)];
  }
  return c;
}

void CalibrationWizard::emit(const Step& s) {
  json e = {{"step", s.id}, {"status", to_string(s.status)}, {"progress", s.progress}};
  if (s.status == Status::done) e["quality"] = s.quality;
  if (s.status == Status::refused) {
    e["reason"] = s.reason;
    e["detail"] = s.detail;
  }
  events_.push_back(std::move(e));
}

std::vector<json> CalibrationWizard::take_events() {
  std::vector<json> out;
  out.swap(events_);
  return out;
}

json CalibrationWizard::to_json() const {
  json steps = json::array();
  for (const Step& s : steps_) {
    json j = {{"id", s.id},
              {"title", s.title},
              {"instruction", s.instruction},
              {"duration_s", s.duration_s},
              {"required", s.required},
              {"status", to_string(s.status)},
              {"progress", s.progress}};
    if (s.status == Status::done) {
      j["quality"] = s.quality;
      j["quality_unit"] = s.quality_unit;
    }
    if (!s.reason.empty()) j["reason"] = s.reason;
    if (!s.detail.empty()) j["detail"] = s.detail;
    steps.push_back(std::move(j));
  }
  return {{"steps", steps}, {"complete", complete()}, {"missing", missing_steps()}};
}

// --- Profile JSON --------------------------------------------------------------------------

namespace {
json vec(Vec3 v) { return json::array({v.x, v.y, v.z}); }
Vec3 vec_from(const json& j, const std::string& field) {
  if (!j.is_array() || j.size() != 3) throw std::runtime_error(field + ": expected 3 numbers");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}
}  // namespace

json calibration_to_json(const GloveCalibration& c) {
  json imus = json::object();
  for (int i = 0; i < kImuCount; ++i) {
    const ImuCalibration& m = c.imu[static_cast<std::size_t>(i)];
    imus[kImuNames[static_cast<std::size_t>(i)]] = {
        {"mounting", {m.mounting.w, m.mounting.x, m.mounting.y, m.mounting.z}},
        {"gyro_bias_deg_s", vec(m.gyro_bias_deg_s)},
        {"acc_offset_g", vec(m.acc_offset_g)},
        {"acc_scale", vec(m.acc_scale)},
        {"mag_hard_iron_uT", vec(m.mag_hard_iron_uT)},
        {"mag_soft_iron", m.mag_soft_iron}};
  }
  json fingers = json::object();
  for (int f = 0; f < kFingerCount; ++f) {
    const FingerRange& r = c.fingers[static_cast<std::size_t>(f)];
    fingers[kImuNames[static_cast<std::size_t>(f + 1)]] = {{"flex_open_deg", r.flex_open_deg},
                                                           {"flex_closed_deg", r.flex_closed_deg},
                                                           {"calibrated", r.calibrated}};
  }
  const Quat& q = c.neutral.wrist_q;
  return {{"imu", imus},
          {"fingers", fingers},
          {"neutral", {{"present", c.neutral.present}, {"wrist_q", {q.w, q.x, q.y, q.z}}}}};
}

GloveCalibration calibration_from_json(const json& j) {
  GloveCalibration c;
  try {
    for (int i = 0; i < kImuCount; ++i) {
      const std::string name = kImuNames[static_cast<std::size_t>(i)];
      if (!j.contains("imu") || !j["imu"].contains(name)) continue;
      const json& m = j["imu"][name];
      ImuCalibration& out = c.imu[static_cast<std::size_t>(i)];
      const json& q = m.at("mounting");
      out.mounting = normalized(
          Quat{q.at(0).get<double>(), q.at(1).get<double>(), q.at(2).get<double>(), q.at(3).get<double>()});
      out.gyro_bias_deg_s = vec_from(m.at("gyro_bias_deg_s"), "imu." + name + ".gyro_bias_deg_s");
      out.acc_offset_g = vec_from(m.at("acc_offset_g"), "imu." + name + ".acc_offset_g");
      out.acc_scale = vec_from(m.at("acc_scale"), "imu." + name + ".acc_scale");
      out.mag_hard_iron_uT = vec_from(m.at("mag_hard_iron_uT"), "imu." + name + ".mag_hard_iron_uT");
      out.mag_soft_iron = m.at("mag_soft_iron").get<std::array<double, 9>>();
    }
    for (int f = 0; f < kFingerCount; ++f) {
      const std::string name = kImuNames[static_cast<std::size_t>(f + 1)];
      if (!j.contains("fingers") || !j["fingers"].contains(name)) continue;
      const json& r = j["fingers"][name];
      c.fingers[static_cast<std::size_t>(f)] = {r.at("flex_open_deg").get<double>(),
                                                r.at("flex_closed_deg").get<double>(),
                                                r.at("calibrated").get<bool>()};
    }
    if (j.contains("neutral")) {
      const json& q = j["neutral"].at("wrist_q");
      c.neutral.present = j["neutral"].at("present").get<bool>();
      c.neutral.wrist_q = normalized(
          Quat{q.at(0).get<double>(), q.at(1).get<double>(), q.at(2).get<double>(), q.at(3).get<double>()});
    }
  } catch (const json::exception& e) {
    throw std::runtime_error(std::string("calibration profile: ") + e.what());
  }
  std::string why;
  if (!validate(c, &why)) throw std::runtime_error("calibration profile: " + why);
  return c;
}

}  // namespace g2u::app
