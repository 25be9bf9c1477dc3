// Board outputs and inputs on ESP-IDF v5.2 drivers (see board_io.hpp).
#include "board_io.hpp"

#include "driver/gpio.h"
#include "driver/ledc.h"
#include "esp_adc/adc_cali.h"
#include "esp_adc/adc_cali_scheme.h"
#include "esp_adc/adc_oneshot.h"
#include "sdkconfig.h"

namespace g2u::esp32 {
namespace {

constexpr ledc_timer_bit_t kDutyBits = LEDC_TIMER_11_BIT;  // 80 MHz / 20 kHz = 4000 -> 11 bits max
constexpr std::uint32_t kDutyMax = (1u << 11) - 1;
constexpr double kDividerRatio = 2.0;  // 100k / 100k

adc_oneshot_unit_handle_t g_adc = nullptr;
adc_cali_handle_t g_cali = nullptr;

double read_battery(void*) {
  int raw = 0, mv = 0;
  if (g_adc == nullptr ||
      adc_oneshot_read(g_adc, static_cast<adc_channel_t>(CONFIG_G2U_BATTERY_ADC_CHANNEL), &raw) != ESP_OK) {
    return -1.0;
  }
  if (g_cali == nullptr || adc_cali_raw_to_voltage(g_cali, raw, &mv) != ESP_OK) return -1.0;
  return kDividerRatio * mv / 1000.0;
}

}  // namespace

void board_io_init() {
  ledc_timer_config_t t = {};
  t.speed_mode = LEDC_LOW_SPEED_MODE;
  t.duty_resolution = kDutyBits;
  t.timer_num = LEDC_TIMER_0;
  t.freq_hz = 20000;
  t.clk_cfg = LEDC_AUTO_CLK;
  ledc_timer_config(&t);
  ledc_channel_config_t c = {};
  c.gpio_num = CONFIG_G2U_PIN_MOTOR;
  c.speed_mode = LEDC_LOW_SPEED_MODE;
  c.channel = LEDC_CHANNEL_0;
  c.timer_sel = LEDC_TIMER_0;
  c.duty = 0;  // motors off from power-up
  ledc_channel_config(&c);

  gpio_reset_pin(static_cast<gpio_num_t>(CONFIG_G2U_PIN_LED));
  gpio_set_direction(static_cast<gpio_num_t>(CONFIG_G2U_PIN_LED), GPIO_MODE_OUTPUT);
  gpio_reset_pin(static_cast<gpio_num_t>(CONFIG_G2U_PIN_BUTTON));
  gpio_set_direction(static_cast<gpio_num_t>(CONFIG_G2U_PIN_BUTTON), GPIO_MODE_INPUT);
  gpio_set_pull_mode(static_cast<gpio_num_t>(CONFIG_G2U_PIN_BUTTON), GPIO_PULLUP_ONLY);

  adc_oneshot_unit_init_cfg_t u = {};
  u.unit_id = ADC_UNIT_1;
  if (adc_oneshot_new_unit(&u, &g_adc) == ESP_OK) {
    adc_oneshot_chan_cfg_t ch = {};
    ch.atten = ADC_ATTEN_DB_12;  // up to ~3.1 V at the pin: 4.2 V cell / 2
    ch.bitwidth = ADC_BITWIDTH_DEFAULT;
    adc_oneshot_config_channel(g_adc, static_cast<adc_channel_t>(CONFIG_G2U_BATTERY_ADC_CHANNEL), &ch);
    adc_cali_line_fitting_config_t cc = {};  // the ESP32 (not S3) supports line fitting
    cc.unit_id = ADC_UNIT_1;
    cc.atten = ADC_ATTEN_DB_12;
    cc.bitwidth = ADC_BITWIDTH_DEFAULT;
    if (adc_cali_create_scheme_line_fitting(&cc, &g_cali) != ESP_OK) g_cali = nullptr;
  }
}

void set_motor(const fw::MotorOutput& m) {
  const double duty = m.on ? (m.duty < 0.0 ? 0.0 : (m.duty > 1.0 ? 1.0 : m.duty)) : 0.0;
  ledc_set_duty(LEDC_LOW_SPEED_MODE, LEDC_CHANNEL_0, static_cast<std::uint32_t>(duty * kDutyMax));
  ledc_update_duty(LEDC_LOW_SPEED_MODE, LEDC_CHANNEL_0);
}

void update_led(LedPattern p, std::int64_t now_us) {
  const std::int64_t ms = now_us / 1000;
  bool on = false;
  switch (p) {
    case LedPattern::wifi_wait:
      on = (ms / 500) % 2 == 0;
      break;  // slow blink
    case LedPattern::zero_offset:
      on = true;
      break;  // solid: hold still
    case LedPattern::moving:
      on = (ms / 100) % 2 == 0;
      break;  // fast blink: hand moved
    case LedPattern::streaming:
      on = (ms % 2000) < 50;
      break;  // short heartbeat
    case LedPattern::fault:
      on = (ms % 1000) < 100 || ((ms % 1000) >= 200 && (ms % 1000) < 300);
      break;
  }
  gpio_set_level(static_cast<gpio_num_t>(CONFIG_G2U_PIN_LED), on ? 1 : 0);
}

bool button_raw() { return gpio_get_level(static_cast<gpio_num_t>(CONFIG_G2U_PIN_BUTTON)) == 0; }

fw::BatteryHook battery_hook() { return {&read_battery, nullptr}; }

}  // namespace g2u::esp32
