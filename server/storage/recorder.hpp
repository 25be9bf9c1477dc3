// Session recorder: a writer thread behind a bounded queue, batching the streams into SQLite.
// Every record call is non-blocking from the event loop (a short mutex, never disk).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "g2u/types.hpp"
#include "storage/recorder_options.hpp"
#include "storage/storage_types.hpp"

namespace g2u::storage {

struct RecorderStats {
  std::uint64_t enqueued = 0;          ///< records accepted into the queue
  std::uint64_t written = 0;           ///< records committed to the database
  std::uint64_t dropped = 0;           ///< records not kept: queue full, or lost in a failed write
  std::uint64_t no_session = 0;        ///< records refused because no session was open (not an alarm)
  std::uint64_t batches = 0;           ///< committed transactions
  std::uint64_t write_errors = 0;      ///< failed transactions
  std::uint64_t sessions_removed = 0;  ///< by retention
  double writer_cpu_s = 0.0;           ///< CPU time the writer thread has used, s
  std::size_t queue_depth = 0;
  std::size_t queue_high_water = 0;
  std::string last_error;  ///< last write error (kept after recovery)
  bool healthy = true;     ///< false while the last write failed (disk full, I/O error)
};

/// The recorder. All public calls are thread-safe; the record calls are meant for the event loop.
class Recorder {
 public:
  /// Opens or creates the database (WAL), migrates it, takes the console lock (PATH.lock), closes
  /// sessions a crash left open (interrupted = 1, ended at their last recorded time), applies
  /// retention and starts the writer thread. Throws StartupError.
  explicit Recorder(const std::string& db_path, RecorderOptions options = {});
  /// Ends the open session as "shutdown", writes everything queued, joins the writer.
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /// Starts a session (ending an open one first, reason "new_session"). The id is allocated
  /// in memory; the row is written by the writer thread. Never blocks on disk.
  std::int64_t begin_session(const SessionInfo& info);
  /// Ends the open session; reason "stop", "glove_silence", "shutdown"... No-op without one.
  void end_session(TimeUs now_us, const std::string& reason);
  std::optional<std::int64_t> session_id() const;

  /// Each returns false when the queue is full (counted in dropped) or no session is open
  /// (counted in no_session).
  bool input(InputKind kind, TimeUs now_us, std::string_view payload);
  bool estimate(TimeUs now_us, const HandPose& pose);
  bool command(TimeUs now_us, const FlightCommand& cmd);
  bool telemetry(const Telemetry& t);  ///< t.now_us is the time
  bool haptic(TimeUs now_us, const HapticCue& cue);
  /// Gestures, alarms, calibration, UAV action results: kind "gesture" counts as a gesture.
  bool event(TimeUs now_us, std::string_view kind, std::string_view json);

  RecorderStats stats() const;
  /// Blocks until everything queued before the call is committed (tests, shutdown, tools).
  void flush();
  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace g2u::storage
