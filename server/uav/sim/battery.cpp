// LiPo battery model: coulomb counting, a typical cell discharge curve, and IR sag.
#include "uav/sim/battery.hpp"

#include <array>
#include <cmath>

#include "g2u/math.hpp"

namespace g2u::sim {

Battery::Battery(const BatteryParams& p) : p_(p) {
  if (p_.cells < 1) p_.cells = 1;
  if (!(p_.capacity_mah > 0.0)) p_.capacity_mah = 5000.0;
  if (!(p_.internal_resistance_ohm >= 0.0)) p_.internal_resistance_ohm = 0.0;
  p_.initial_pct = clamp(std::isfinite(p_.initial_pct) ? p_.initial_pct : 100.0, 0.0, 100.0);
}

void Battery::step(double current_a, double dt_s) {
  if (!std::isfinite(current_a) || current_a < 0.0) current_a = 0.0;
  if (!std::isfinite(dt_s) || dt_s < 0.0) dt_s = 0.0;
  s_.current_a = current_a;
  s_.consumed_mah += current_a * dt_s * (1000.0 / 3600.0);
}

double Battery::remaining_pct() const {
  const double pct = p_.initial_pct - 100.0 * s_.consumed_mah / p_.capacity_mah;
  return pct > 0.0 ? pct : 0.0;
}

double Battery::cell_ocv_v(double soc) {
  // A typical LiPo discharge curve (resting voltage per cell against state of charge).
  static constexpr std::array<double, 7> kSoc = {0.0, 0.05, 0.1, 0.2, 0.5, 0.8, 1.0};
  static constexpr std::array<double, 7> kVolt = {3.30, 3.50, 3.60, 3.70, 3.80, 3.95, 4.20};
  soc = clamp(soc, 0.0, 1.0);
  for (std::size_t i = 1; i < kSoc.size(); ++i) {
    if (soc <= kSoc[i]) {
      const double f = (soc - kSoc[i - 1]) / (kSoc[i] - kSoc[i - 1]);
      return kVolt[i - 1] + f * (kVolt[i] - kVolt[i - 1]);
    }
  }
  return kVolt.back();
}

double Battery::open_circuit_v() const { return p_.cells * cell_ocv_v(remaining_pct() / 100.0); }

double Battery::voltage_v() const {
  const double v = open_circuit_v() - s_.current_a * p_.internal_resistance_ohm;
  return v > 0.0 ? v : 0.0;
}

}  // namespace g2u::sim
