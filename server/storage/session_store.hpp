// Read side of the session database for the review API, replay and export: summaries, detail,
// downsampled series, CSV export, raw inputs. Safe beside a recording console (WAL).
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "storage/storage_types.hpp"
#include "storage/streams.hpp"

namespace g2u::storage {

namespace sql {
class Db;
}

class SessionStore {
 public:
  /// Opens (and migrates) the database; never takes the console lock. Throws StartupError.
  explicit SessionStore(const std::string& db_path);
  ~SessionStore();
  SessionStore(const SessionStore&) = delete;
  SessionStore& operator=(const SessionStore&) = delete;

  /// Summaries, newest first (docs/api.md "Sessions").
  nlohmann::json list() const;
  /// Summary + config snapshot + software version + available series + events; nullopt if absent.
  std::optional<nlohmann::json> get(std::int64_t id) const;
  /// What begin_session was given; nullopt if absent (replay uses the config snapshot).
  std::optional<SessionInfo> info(std::int64_t id) const;
  /// Deletes a finished session. False when absent or still recording (end not written).
  bool remove(std::int64_t id);
  /// False when absent.
  bool set_notes(std::int64_t id, const std::string& notes);

  /// Series by name over [from_s, to_s] (seconds since the session start, both optional),
  /// downsampled to at most max_points points keeping every bucket's min and max per series:
  /// {"t_s":[...], "series":{"name":[v|null,...]}, "downsampled":bool}. nullopt when the session
  /// is absent; throws std::invalid_argument naming an unknown series.
  std::optional<nlohmann::json> series(std::int64_t id, const std::vector<std::string>& names,
                                       std::optional<double> from_s, std::optional<double> to_s,
                                       std::size_t max_points) const;
  /// Every series name the store knows.
  static std::vector<std::string> series_names();

  /// The CSV streams: inputs, estimates, commands, telemetry, haptics, events.
  static std::vector<std::string> export_streams();
  /// Writes one stream as CSV (header line first). False when the session is absent; throws
  /// std::invalid_argument for an unknown stream.
  bool export_csv(std::int64_t id, const std::string& stream, std::ostream& out) const;

  /// For replay: every recorded input, bit-identical, in recorded order.
  std::vector<InputRow> inputs(std::int64_t id) const;
  /// For replay comparison: the recorded commands and haptic cues, exact, in recorded order.
  std::vector<CommandRow> commands(std::int64_t id) const;
  std::vector<HapticRow> haptics(std::int64_t id) const;

 private:
  bool exists(std::int64_t id) const;
  template <class F>
  void for_each_chunk(std::int64_t id, Stream s, std::optional<TimeUs> from_us, std::optional<TimeUs> to_us,
                      F&& f) const;
  std::unique_ptr<sql::Db> db_;
  mutable std::mutex m_;
};

}  // namespace g2u::storage
