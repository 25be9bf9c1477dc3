// Command-line option parsing shared by the subcommands.
#include "app/cli.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>

namespace g2u::app {

Cli::Cli(const Args& args, const std::set<std::string>& options, const std::set<std::string>& flags) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      help_ = true;
      continue;
    }
    if (a.rfind("--", 0) != 0 || a == "--") {
      positional_.push_back(a);
      continue;
    }
    std::string name = a;
    std::optional<std::string> value;
    if (const auto eq = a.find('='); eq != std::string::npos) {
      name = a.substr(0, eq);
      value = a.substr(eq + 1);
    }
    if (flags.count(name) != 0) {
      if (value) throw UsageError(name + " takes no value");
      flags_.insert(name);
      continue;
    }
    if (options.count(name) == 0) throw UsageError("unknown option " + name);
    if (!value) {
      if (i + 1 >= args.size()) throw UsageError(name + " needs a value");
      value = args[++i];
    }
    if (values_.count(name) != 0) throw UsageError(name + " given twice");
    values_[name] = *value;
  }
}

std::optional<std::string> Cli::get(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::string Cli::get_or(const std::string& name, const std::string& fallback) const {
  return get(name).value_or(fallback);
}

std::optional<double> Cli::number(const std::string& name, double lo, double hi) const {
  const auto text = get(name);
  if (!text) return std::nullopt;
  double v = 0.0;
  const char* end = text->data() + text->size();
  const auto [ptr, ec] = std::from_chars(text->data(), end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v)) {
    throw UsageError(name + ": '" + *text + "' is not a number");
  }
  if (v < lo || v > hi) {
    throw UsageError(name + ": " + *text + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) +
                     "]");
  }
  return v;
}

HostPort parse_host_port(const std::string& text, const std::string& what) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos) throw UsageError(what + ": expected HOST:PORT, got '" + text + "'");
  HostPort hp;
  hp.host = text.substr(0, colon);
  if (hp.host.size() >= 2 && hp.host.front() == '[' && hp.host.back() == ']') {
    hp.host = hp.host.substr(1, hp.host.size() - 2);
  }
  if (hp.host.empty()) hp.host = "0.0.0.0";
  const std::string port = text.substr(colon + 1);
  unsigned value = 0;
  const auto [ptr, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (ec != std::errc() || ptr != port.data() + port.size() || port.empty() || value > 65535) {
    throw UsageError(what + ": bad port '" + port + "'");
  }
  hp.port = static_cast<std::uint16_t>(value);
  return hp;
}

}  // namespace g2u::app
