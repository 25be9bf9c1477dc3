// Ready to fly? The go/no-go checklist: the glove side and the vehicle side in one list.
//
// Pure: every fact comes in PreflightInputs. An item that fails blocks (no-go); an unknown item
// (not reported, or advisory such as a glove without a calibration profile) is shown but does
// not block; "na" does not apply to this vehicle. Takeoff also needs the vehicle armed.
#pragma once

#include <string>
#include <vector>

#include "uav/uav_link.hpp"

namespace g2u::app {

struct PreflightItem {
  std::string id;     ///< glove_fresh, glove_calibrated, reference_set, uav_link, prearm, ...
  std::string label;  ///< "Glove streaming"
  uav::Check state = uav::Check::unknown;
  std::string detail;
};

struct Preflight {
  bool go = false;  ///< no item fails
  std::vector<PreflightItem> items;
  /// The first failing item, or nullptr.
  const PreflightItem* first_failure() const;
};

struct PreflightInputs {
  bool glove_fresh = false;
  double glove_rate_hz = 0.0;
  bool glove_calibrated = false;
  bool reference_set = false;
  bool link_ok = false;
  std::string link_detail;
  bool armed = false;
  double battery_pct = 0.0;  ///< NaN unknown
  uav::VehicleStatus vehicle;
};

/// Below this the battery item fails, %.
inline constexpr double kMinTakeoffBatteryPct = 20.0;

Preflight assess_preflight(const PreflightInputs& in);

}  // namespace g2u::app
