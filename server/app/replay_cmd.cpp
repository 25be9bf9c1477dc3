// g2u replay and g2u export: re-run a recorded session, or write its streams as CSV files.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "app/cli.hpp"
#include "app/commands.hpp"
#include "app/files.hpp"
#include "app/session_replay.hpp"
#include "storage/session_store.hpp"

namespace g2u::app {

namespace {

constexpr const char* kReplayUsage = R"(usage: g2u replay SESSION [--db PATH] [--quiet]

Re-runs session SESSION (its id, see GET /api/sessions) through the pipeline with the config and
calibration it was recorded with: every recorded glove datagram, telemetry message, control tick
and operator request, in order and with its recorded time. Compares every command and haptic cue
it produces with the recorded ones, bit for bit.

Prints a summary and the first difference. Exit code 0 only when identical, 1 when they differ or
the session cannot be read, 2 for a bad command line.

options:
  --db PATH   session database (default DATA_DIR/sessions.db, see g2u serve --help)
  --quiet     no progress lines
)";

constexpr const char* kExportUsage = R"(usage: g2u export SESSION --out DIR [--db PATH]

Writes every stream of session SESSION as CSV files into DIR (created if missing):
session-ID-STREAM.csv for each stream (inputs, estimates, commands, telemetry, haptics, events).

options:
  --out DIR   where the files go (required)
  --db PATH   session database (default DATA_DIR/sessions.db)
)";

std::int64_t session_arg(const Cli& cli) {
  if (cli.positional().size() != 1) throw UsageError("expected one SESSION id");
  const std::string& s = cli.positional().front();
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (end == s.c_str() || *end != '\0' || v <= 0)
    throw UsageError("SESSION must be a positive integer, got '" + s + "'");
  return v;
}

std::string db_arg(const Cli& cli) {
  std::string path = cli.get_or("--db", default_data_dir() + "/sessions.db");
  if (!std::filesystem::exists(path)) {
    throw std::runtime_error("no session database at " + path + " (give --db PATH)");
  }
  return path;
}

}  // namespace

int run_replay(const Args& args) {
  const Cli cli(args, {"--db"}, {"--quiet"});
  if (cli.help()) {
    std::fputs(kReplayUsage, stdout);
    return kExitOk;
  }
  const std::int64_t id = session_arg(cli);
  storage::SessionStore store(db_arg(cli));
  const bool quiet = cli.flag("--quiet");
  const ReplayReport r = replay_session(store, id, [quiet](std::size_t done, std::size_t total) {
    if (!quiet) std::fprintf(stderr, "replay: %zu / %zu inputs\n", done, total);
  });
  std::printf(
      "session %lld: %zu inputs (%zu glove frames, %zu telemetry, %zu ticks, %zu operator requests)\n",
      static_cast<long long>(id), r.inputs, r.frames, r.telemetry, r.ticks, r.operator_inputs);
  std::printf("commands: %zu recorded, %zu replayed, %zu differ\n", r.commands_recorded, r.commands_replayed,
              r.command_differences);
  std::printf("haptic cues: %zu recorded, %zu replayed, %zu differ\n", r.haptics_recorded, r.haptics_replayed,
              r.haptic_differences);
  if (r.identical()) {
    std::printf("identical\n");
    return kExitOk;
  }
  std::printf("DIFFERENT: %s\n", r.first_difference ? r.first_difference->c_str() : "counts differ");
  return kExitFailure;
}

int run_export(const Args& args) {
  const Cli cli(args, {"--db", "--out"}, {});
  if (cli.help()) {
    std::fputs(kExportUsage, stdout);
    return kExitOk;
  }
  const std::int64_t id = session_arg(cli);
  const auto out = cli.get("--out");
  if (!out) throw UsageError("--out DIR is required");
  storage::SessionStore store(db_arg(cli));
  if (!store.get(id)) {
    std::fprintf(stderr, "g2u export: no session %lld\n", static_cast<long long>(id));
    return kExitFailure;
  }
  std::error_code ec;
  std::filesystem::create_directories(*out, ec);
  if (ec) throw std::runtime_error("cannot create " + *out + ": " + ec.message());
  for (const std::string& stream : storage::SessionStore::export_streams()) {
    const std::string path = *out + "/session-" + std::to_string(id) + "-" + stream + ".csv";
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot write " + path);
    store.export_csv(id, stream, f);
    if (!f.flush()) throw std::runtime_error("cannot write " + path + " (disk full?)");
    std::printf("%s\n", path.c_str());
  }
  return kExitOk;
}

}  // namespace g2u::app
