// The g2u subcommands: each is `int run_NAME(const std::vector<std::string>& args)` (args after
// the subcommand name) returning the process exit code. Registered in main.cpp's table.
#pragma once

#include <string>
#include <vector>

namespace g2u::app {

using Args = std::vector<std::string>;

/// Exit codes shared by all subcommands.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  ///< the command ran and failed (bad data, check failed)
inline constexpr int kExitUsage = 2;    ///< bad command line

int run_version(const Args& args);
int run_estimate(const Args& args);   ///< g2u estimate: wrist estimator over an IMU CSV
int run_glove_sim(const Args& args);  ///< g2u glove-sim: the virtual glove on UDP
int run_glove(const Args& args);      ///< g2u glove: pair the operator's glove (frame authentication)
int run_serve(const Args& args);      ///< g2u serve: the console
int run_replay(const Args& args);     ///< g2u replay: re-run a recorded session and compare
int run_export(const Args& args);     ///< g2u export: a session as CSV files
int run_config(const Args& args);     ///< g2u config: defaults, checks and docs of the settings
int run_drone_sim(const Args& args);  ///< g2u drone-sim: simulated PX4-like autopilot on MAVLink

}  // namespace g2u::app
