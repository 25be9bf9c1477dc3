// Glove firmware entry point: a thin ESP-IDF shell that reads the IMUs at the sampling rate,
// hands them to the firmware core, sends its frames over UDP and drives the motors from it.
// All logic (filtering, zero offset, encoding, haptics, debounce) lives in firmware/core.
#include <cstring>

#include "board_io.hpp"
#include "esp_log.h"
#include "esp_timer.h"
#include "freertos/FreeRTOS.h"
#include "freertos/task.h"
#include "g2u_fw/glove_core.hpp"
#include "g2u_fw/sample_scheduler.hpp"
#include "gy91.hpp"
#include "net.hpp"
#include "nvs.h"
#include "sdkconfig.h"

namespace {

constexpr const char* kTag = "g2u";

g2u::esp32::Gy91Bus g_imus;
g2u::esp32::ConsoleLink g_link;

g2u::esp32::LedPattern led_for(g2u::fw::ZeroOffsetStatus z) {
  using g2u::fw::ZeroOffsetStatus;
  switch (z) {
    case ZeroOffsetStatus::collecting:
      return g2u::esp32::LedPattern::zero_offset;
    case ZeroOffsetStatus::moving:
      return g2u::esp32::LedPattern::moving;
    case ZeroOffsetStatus::failed:
    case ZeroOffsetStatus::calibrated:
      return g2u::esp32::LedPattern::streaming;
  }
  return g2u::esp32::LedPattern::fault;
}

/// The boot counter of authenticated frames (docs/protocol.md): read from NVS, incremented and
/// committed before the first signed frame, so no two power-ups sign with the same boot.
bool next_boot(std::uint32_t* boot) {
  nvs_handle_t h;
  if (nvs_open("g2u", NVS_READWRITE, &h) != ESP_OK) return false;
  std::uint32_t last = 0;
  nvs_get_u32(h, "boot", &last);  // absent: 0
  const bool ok = last != UINT32_MAX && nvs_set_u32(h, "boot", last + 1) == ESP_OK && nvs_commit(h) == ESP_OK;
  nvs_close(h);
  if (ok) *boot = last + 1;
  return ok;
}

void sampling_task(void*) {
  using namespace g2u;
  fw::GloveCoreParams p;
  std::strncpy(p.glove_id, CONFIG_G2U_GLOVE_ID, fw::kMaxGloveIdChars);
  // The key from `g2u glove pair` (menuconfig); empty: unauthenticated frames, as before.
  if (std::strlen(CONFIG_G2U_GLOVE_KEY) > 0) {
    if (!fw::parse_glove_key(CONFIG_G2U_GLOVE_KEY, &p.key)) {
      ESP_LOGE(kTag, "G2U_GLOVE_KEY is not 64 hex digits: not sending");
      vTaskDelete(nullptr);
    }
    if (!next_boot(&p.boot)) {
      ESP_LOGE(kTag, "boot counter: NVS unavailable: not sending signed frames that could repeat");
      vTaskDelete(nullptr);
    }
    p.sign = true;
    ESP_LOGI(kTag, "signing frames, boot %u", static_cast<unsigned>(p.boot));
  }
  p.layout_mask = static_cast<std::uint8_t>(0x01 | ((CONFIG_G2U_FINGER_MASK & 0x1F) << 1));
  static fw::GloveCore core(p);  // static: ~2 KB of filter state off the task stack
  core.set_battery_hook(esp32::battery_hook());

  std::uint8_t fitted = 0;
  for (int ch = 0; ch < fw::kMaxImus; ++ch) {
    if (((p.layout_mask >> ch) & 1u) == 0) continue;
    const bool mag = ch == 0;  // magnetometer on the wrist only (heading); fingers need acc + gyro
    if (g_imus.configure(ch, mag))
      fitted = static_cast<std::uint8_t>(fitted | (1u << ch));
    else
      ESP_LOGE(kTag, "IMU on mux channel %d (%s) not found", ch, fw::kImuSlotNames[ch]);
  }

  fw::SampleScheduler sched({static_cast<double>(CONFIG_G2U_SAMPLE_RATE_HZ), 2});
  static char frame[fw::kMaxDatagramBytes];
  static char rx[fw::kMaxHapticCommandBytes + 1];
  std::array<fw::ImuReading, fw::kMaxImus> raw{};
  fw::ZeroOffsetStatus zero = fw::ZeroOffsetStatus::collecting;
  sched.start(static_cast<std::uint64_t>(esp_timer_get_time()));
  while (true) {
    const auto now = static_cast<std::uint64_t>(esp_timer_get_time());
    // Haptic commands first: they may switch the motors off.
    for (std::size_t n; (n = g_link.poll(rx, sizeof rx)) > 0;) core.on_datagram(rx, n, now);
    core.update_haptics(now);
    esp32::set_motor(core.motor_output(now));

    const fw::SampleScheduler::Tick tick = sched.poll(now);
    if (tick.due) {
      std::uint8_t ok = 0;
      for (int ch = 0; ch < fw::kMaxImus; ++ch) {
        if (((fitted >> ch) & 1u) != 0 && g_imus.read(ch, ch == 0, &raw[static_cast<std::size_t>(ch)])) {
          ok = static_cast<std::uint8_t>(ok | (1u << ch));
        }
      }
      const fw::SampleResult r =
          core.sample(tick.deadline_us, raw, ok, esp32::button_raw(), frame, sizeof frame);
      if (r.len > 0) g_link.send(frame, r.len);
      zero = r.zero;
    }
    esp32::update_led(!esp32::wifi_connected() ? esp32::LedPattern::wifi_wait
                      : (fitted & 1u) == 0     ? esp32::LedPattern::fault
                                               : led_for(zero),
                      static_cast<std::int64_t>(now));
    // Sleep until the next deadline (1 kHz tick); a late wake is absorbed by the scheduler.
    const std::int64_t wait_us = static_cast<std::int64_t>(sched.next_deadline_us()) - esp_timer_get_time();
    vTaskDelay(wait_us > 1500 ? pdMS_TO_TICKS(wait_us / 1000) : 1);
  }
}

}  // namespace

extern "C" void app_main() {
  g2u::esp32::board_io_init();
  g2u::esp32::set_motor({});  // motors off before anything else
  if (!g_imus.init(CONFIG_G2U_PIN_SDA, CONFIG_G2U_PIN_SCL, CONFIG_G2U_MUX_ADDR)) {
    ESP_LOGE(kTag, "I2C bus init failed");
  }
  g2u::esp32::wifi_start();
  while (!g2u::esp32::wifi_connected()) {
    g2u::esp32::update_led(g2u::esp32::LedPattern::wifi_wait, esp_timer_get_time());
    vTaskDelay(pdMS_TO_TICKS(50));
  }
  while (!g_link.open(CONFIG_G2U_CONSOLE_HOST, CONFIG_G2U_CONSOLE_PORT)) vTaskDelay(pdMS_TO_TICKS(1000));
  // Core 1: away from the Wi-Fi stack on core 0; high priority so sampling stays regular.
  xTaskCreatePinnedToCore(sampling_task, "g2u_sample", 8192, nullptr, 10, nullptr, 1);
}
