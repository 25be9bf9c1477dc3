// LiPo battery model for the simulator: charge integrated from current, open-circuit voltage curve, sag.
#pragma once

namespace g2u::sim {

struct BatteryParams {
  int cells = 4;                          ///< cells in series. Default 4 (4S LiPo).
  double capacity_mah = 5000.0;           ///< usable capacity, mAh. Default 5000.
  double internal_resistance_ohm = 0.06;  ///< whole pack, ohm (voltage sag = I * R). Default 0.06.
  double initial_pct = 100.0;             ///< state of charge at reset, %. Default 100.
};

struct BatteryState {
  double consumed_mah = 0.0;  ///< charge drawn since reset, mAh
  double current_a = 0.0;     ///< current of the last step, A
};

/// A pack discharged by a given current. No clock: step(current, dt) integrates.
class Battery {
 public:
  explicit Battery(const BatteryParams& p = {});
  /// Draws current_a (>= 0, A) for dt_s (s). Negative or non-finite values count as 0.
  void step(double current_a, double dt_s);
  /// Remaining charge, % (0..100), non-increasing.
  double remaining_pct() const;
  /// Terminal voltage under the last current, V (open-circuit minus sag, never below 0).
  double voltage_v() const;
  /// Open-circuit pack voltage at the present charge, V.
  double open_circuit_v() const;
  const BatteryParams& params() const { return p_; }
  const BatteryState& state() const { return s_; }
  void set_state(const BatteryState& s) { s_ = s; }
  void reset() { s_ = {}; }

  /// Open-circuit voltage of one LiPo cell at state of charge soc (0..1), V: piecewise linear.
  static double cell_ocv_v(double soc);

 private:
  BatteryParams p_;
  BatteryState s_;
};

}  // namespace g2u::sim
