// Fuzz target: config files (app/config.hpp: load_config_file, apply_json, to_json). The input is
// the file's text.
//
// Checks: load_config_file either returns or throws std::runtime_error (nothing else escapes), and
// it succeeds exactly when the text is JSON that apply_json accepts over the defaults; a refused
// document leaves the config unchanged (apply_json's contract); an accepted one written back with
// to_json loads again to the same settings, and applying the same document twice changes nothing.
#include <unistd.h>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "app/config.hpp"
#include "fuzz/fuzz_check.hpp"

namespace {

using g2u::fuzz::check;
namespace app = g2u::app;
using nlohmann::json;

const std::string& scratch_path() {
  static const std::string path = [] {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir != nullptr && *dir != '\0' ? dir : "/tmp") + "/g2u-config-fuzz-" +
           std::to_string(::getpid()) + ".json";
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const app::Config defaults = app::default_config();
  static const std::string defaults_text = app::to_json(defaults).dump();
  const std::string text(g2u::fuzz::as_text(data, size));
  {
    std::ofstream out(scratch_path(), std::ios::binary | std::ios::trunc);
    out << text;
  }
  std::optional<app::Config> loaded;
  std::string load_error;
  try {
    loaded = app::load_config_file(scratch_path());
  } catch (const std::runtime_error& e) {
    load_error = e.what();
  }

  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded()) {
    check(!loaded, "load_config_file accepted text that is not JSON");
    return 0;
  }
  app::Config c = defaults;
  const app::ConfigErrors errors = app::apply_json(c, j);
  if (!errors.empty()) {
    check(!loaded, "load_config_file accepted what apply_json refuses (%s)", errors.front().field.c_str());
    check(app::to_json(c).dump() == defaults_text, "a refused document changed the config");
    for (const app::ConfigError& e : errors) check(!e.message.empty(), "an error without a message");
    return 0;
  }
  check(loaded.has_value(), "load_config_file refused what apply_json accepts: %s", load_error.c_str());
  const json written = app::to_json(c);
  check(app::to_json(*loaded) == written, "load_config_file and apply_json disagree");

  app::Config back = defaults;
  const app::ConfigErrors back_errors = app::apply_json(back, written);
  check(back_errors.empty(), "to_json of an accepted config is refused: %s: %s",
        back_errors.empty() ? "" : back_errors.front().field.c_str(),
        back_errors.empty() ? "" : back_errors.front().message.c_str());
  check(app::to_json(back) == written, "to_json -> apply_json does not round-trip");

  const app::ConfigErrors twice = app::apply_json(c, j);
  check(twice.empty() && app::to_json(c) == written, "applying the same document twice changed it");
  return 0;
}
