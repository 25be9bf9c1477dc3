// Minimal command-line option parsing shared by the subcommands: --name VALUE, --name=VALUE, flags.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/commands.hpp"

namespace g2u::app {

/// A bad command line: the message says what and the subcommand exits with kExitUsage.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Cli {
 public:
  /// options: names taking a value ("--http"); flags: names without ("--no-mag").
  /// Throws UsageError on an unknown name, a missing value, or a repeated option.
  Cli(const Args& args, const std::set<std::string>& options, const std::set<std::string>& flags);

  bool help() const { return help_; }
  bool flag(const std::string& name) const { return flags_.count(name) != 0; }
  std::optional<std::string> get(const std::string& name) const;
  std::string get_or(const std::string& name, const std::string& fallback) const;
  /// Parses a number option; throws UsageError naming the option when it is not a number or
  /// outside [lo, hi].
  std::optional<double> number(const std::string& name, double lo, double hi) const;
  const std::vector<std::string>& positional() const { return positional_; }

 private:
  bool help_ = false;
  std::map<std::string, std::string> values_;
  std::set<std::string> flags_;
  std::vector<std::string> positional_;
};

/// host:port -> parts; throws UsageError naming `what` on a malformed value.
struct HostPort {
  std::string host;
  std::uint16_t port = 0;
};
HostPort parse_host_port(const std::string& text, const std::string& what);

}  // namespace g2u::app
