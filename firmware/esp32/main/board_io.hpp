// Board outputs and simple inputs: vibration motor PWM (LEDC), status LED, Reset-pose button,
// battery voltage (ADC1 behind a 1:2 divider) as the firmware core's battery hook.
#pragma once

#include "g2u_fw/battery.hpp"
#include "g2u_fw/haptic_player.hpp"

namespace g2u::esp32 {

void board_io_init();
/// Drives the motor transistor with the core's output (20 kHz PWM: inaudible for ERM motors).
void set_motor(const fw::MotorOutput& m);
/// Status LED patterns.
enum class LedPattern { wifi_wait, zero_offset, moving, streaming, fault };
/// Call every sample with the current time; blinks according to the pattern.
void update_led(LedPattern p, std::int64_t now_us);
/// Raw level of the Reset-pose button (true = pressed; active low with pull-up).
bool button_raw();
/// The core's battery hook (reads ADC1, calibrated, times the divider ratio).
fw::BatteryHook battery_hook();

}  // namespace g2u::esp32
