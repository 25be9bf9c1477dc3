// Wi-Fi station and UDP link (see net.hpp).
#include "net.hpp"

#include <cstring>

#include "esp_event.h"
#include "esp_log.h"
#include "esp_netif.h"
#include "esp_wifi.h"
#include "freertos/FreeRTOS.h"
#include "freertos/event_groups.h"
#include "lwip/netdb.h"
#include "lwip/sockets.h"
#include "nvs.h"
#include "nvs_flash.h"
#include "sdkconfig.h"

namespace g2u::esp32 {
namespace {

constexpr const char* kTag = "net";
EventGroupHandle_t g_events = nullptr;
constexpr EventBits_t kConnectedBit = BIT0;

void on_event(void*, esp_event_base_t base, std::int32_t id, void*) {
  if (base == WIFI_EVENT && (id == WIFI_EVENT_STA_START || id == WIFI_EVENT_STA_DISCONNECTED)) {
    xEventGroupClearBits(g_events, kConnectedBit);
    esp_wifi_connect();  // retry forever: the glove waits for its network
  } else if (base == IP_EVENT && id == IP_EVENT_STA_GOT_IP) {
    xEventGroupSetBits(g_events, kConnectedBit);
    ESP_LOGI(kTag, "connected");
  }
}

/// Reads the credentials from NVS; stores the menuconfig ones on first boot (or when forced).
void load_credentials(wifi_config_t* wc) {
  nvs_handle_t h;
  std::size_t ssid_len = sizeof wc->sta.ssid, pass_len = sizeof wc->sta.password;
  if (nvs_open("g2u", NVS_READWRITE, &h) != ESP_OK) return;
  const bool have = nvs_get_str(h, "ssid", reinterpret_cast<char*>(wc->sta.ssid), &ssid_len) == ESP_OK &&
                    nvs_get_str(h, "pass", reinterpret_cast<char*>(wc->sta.password), &pass_len) == ESP_OK;
  if (!have || CONFIG_G2U_WIFI_FORCE) {
    std::strncpy(reinterpret_cast<char*>(wc->sta.ssid), CONFIG_G2U_WIFI_SSID, sizeof wc->sta.ssid - 1);
    std::strncpy(reinterpret_cast<char*>(wc->sta.password), CONFIG_G2U_WIFI_PASSWORD,
                 sizeof wc->sta.password - 1);
    nvs_set_str(h, "ssid", CONFIG_G2U_WIFI_SSID);
    nvs_set_str(h, "pass", CONFIG_G2U_WIFI_PASSWORD);
    nvs_commit(h);
  }
  nvs_close(h);
}

}  // namespace

void wifi_start() {
  esp_err_t err = nvs_flash_init();
  if (err == ESP_ERR_NVS_NO_FREE_PAGES || err == ESP_ERR_NVS_NEW_VERSION_FOUND) {
    nvs_flash_erase();
    nvs_flash_init();
  }
  g_events = xEventGroupCreate();
  esp_netif_init();
  esp_event_loop_create_default();
  esp_netif_create_default_wifi_sta();
  wifi_init_config_t cfg = WIFI_INIT_CONFIG_DEFAULT();
  esp_wifi_init(&cfg);
  esp_event_handler_instance_register(WIFI_EVENT, ESP_EVENT_ANY_ID, &on_event, nullptr, nullptr);
  esp_event_handler_instance_register(IP_EVENT, IP_EVENT_STA_GOT_IP, &on_event, nullptr, nullptr);
  wifi_config_t wc = {};
  load_credentials(&wc);
  esp_wifi_set_mode(WIFI_MODE_STA);
  esp_wifi_set_config(WIFI_IF_STA, &wc);
  esp_wifi_start();
  // No modem sleep (ESP-IDF's station default is WIFI_PS_MIN_MODEM): asleep between DTIM beacons
  // the radio holds haptic commands at the access point for up to a beacon interval (~100 ms or
  // more) and delays and bunches our 200 Hz frames, which the console's stale-glove ramp (60 ms)
  // would see as gaps. Costs battery: see firmware/README.md "Wi-Fi power save".
  if (esp_wifi_set_ps(WIFI_PS_NONE) != ESP_OK) ESP_LOGE(kTag, "cannot disable Wi-Fi power save");
}

bool wifi_connected() { return g_events != nullptr && (xEventGroupGetBits(g_events) & kConnectedBit) != 0; }

bool ConsoleLink::open(const char* host, std::uint16_t port) {
  addrinfo hints = {};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  if (getaddrinfo(host, nullptr, &hints, &res) != 0 || res == nullptr) {
    ESP_LOGE(kTag, "cannot resolve console host %s", host);
    return false;
  }
  sockaddr_in a = *reinterpret_cast<sockaddr_in*>(res->ai_addr);
  freeaddrinfo(res);
  a.sin_port = htons(port);
  static_assert(sizeof(sockaddr_in) <= sizeof addr_, "address storage");
  std::memcpy(addr_, &a, sizeof a);
  fd_ = socket(AF_INET, SOCK_DGRAM, IPPROTO_UDP);
  if (fd_ < 0) return false;
  fcntl(fd_, F_SETFL, O_NONBLOCK);
  return true;
}

void ConsoleLink::send(const char* data, std::size_t len) {
  if (fd_ < 0 || !wifi_connected()) return;
  sendto(fd_, data, len, 0, reinterpret_cast<const sockaddr*>(addr_), sizeof(sockaddr_in));
}

std::size_t ConsoleLink::poll(char* buf, std::size_t cap) {
  if (fd_ < 0) return 0;
  const int n = recv(fd_, buf, cap, 0);
  return n > 0 ? static_cast<std::size_t>(n) : 0;
}

}  // namespace g2u::esp32
