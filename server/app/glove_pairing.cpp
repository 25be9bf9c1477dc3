// The operator's paired glove (glove_pairing.hpp).
#include "app/glove_pairing.hpp"

#include <sodium.h>

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "app/files.hpp"

namespace g2u::app {

std::string pairing_path(const std::string& data_dir, const std::string& operator_name) {
  return data_dir + "/pairing-" + operator_name + ".json";
}

std::optional<GlovePairing> load_pairing(const std::string& path) {
  const auto text = read_secret_file(path);
  if (!text) return std::nullopt;
  const nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  const auto bad = [&](const std::string& why) {
    return std::runtime_error(path + ": " + why + " (pair again: g2u glove pair --glove ID --force)");
  };
  if (!j.is_object()) throw bad("not a JSON object");
  if (!j.contains("glove") || !j["glove"].is_string()) throw bad("\"glove\" missing or not a string");
  if (!j.contains("key") || !j["key"].is_string()) throw bad("\"key\" missing or not a string");
  GlovePairing p;
  p.glove_id = j["glove"].get<std::string>();
  const auto key = parse_glove_key(j["key"].get<std::string>());
  if (!key) throw bad("\"key\" is not 64 hex digits");
  p.key = *key;
  if (j.contains("resume")) {
    const nlohmann::json& r = j["resume"];
    const auto u32 = [&](const char* name) {
      if (!r.is_object() || !r.contains(name) || !r[name].is_number_unsigned() ||
          r[name].get<std::uint64_t>() > UINT32_MAX)
        throw bad(std::string("\"resume.") + name + "\" is not a uint32");
      return static_cast<std::uint32_t>(r[name].get<std::uint64_t>());
    };
    p.resume = ReplayMark{u32("boot"), u32("seq")};
  }
  return p;
}

void save_pairing(const std::string& path, const GlovePairing& p) {
  nlohmann::json j{{"glove", p.glove_id}, {"key", glove_key_hex(p.key)}};
  if (p.resume) j["resume"] = {{"boot", p.resume->boot}, {"seq", p.resume->seq}};
  write_secret_file(path, j.dump(2) + "\n");
}

GloveKey generate_glove_key() {
  if (sodium_init() < 0) throw std::runtime_error("libsodium failed to initialise");
  GloveKey k{};
  randombytes_buf(k.data(), k.size());
  return k;
}

}  // namespace g2u::app
