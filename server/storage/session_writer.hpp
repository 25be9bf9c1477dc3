// Writer-thread side of one recorded session: stream encoders, running summary, chunk writes.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "g2u/frame_decoder.hpp"
#include "g2u/types.hpp"
#include "storage/column_codec.hpp"
#include "storage/input_codec.hpp"
#include "storage/sqlite.hpp"
#include "storage/storage_types.hpp"
#include "storage/streams.hpp"

namespace g2u::storage {

/// Running summary of a session, kept current in its sessions row at every commit.
struct SessionSummary {
  std::int64_t frames = 0;           ///< glove datagram inputs
  std::int64_t frames_lost = 0;      ///< seq gaps among them (forward jumps minus one)
  double distance_m = 0.0;           ///< 3-D path length between consecutive telemetry positions
  double max_speed_m_s = 0.0;        ///< highest horizontal ground speed in the telemetry
  std::int64_t haptic_warnings = 0;  ///< rises of the haptic level from 0 to above 0
  std::int64_t gestures = 0;         ///< events of kind "gesture"
  std::int64_t dropped = 0;          ///< records of this session not kept
  std::int64_t bytes = 0;            ///< stored chunk bytes
  TimeUs last_us = 0;                ///< latest recorded time
};

/// Rows per numeric chunk (about 5 s at 200 Hz, 1 s at 1 kHz).
inline constexpr std::size_t kChunkRows = 1024;

class SessionWriter {
 public:
  SessionWriter(sql::Db& db, std::int64_t id, const SessionInfo& info);
  std::int64_t id() const { return id_; }
  /// Inserts the sessions row.
  void insert_row();
  void input(InputKind kind, TimeUs now_us, std::string_view payload);
  void estimate(TimeUs now_us, const HandPose& p);
  void command(TimeUs now_us, const FlightCommand& c);
  void telemetry(const Telemetry& t);
  void haptic(TimeUs now_us, const HapticCue& c);
  void event(TimeUs now_us, std::string_view kind, std::string_view json);
  /// Writes the pending chunks and the summary (inside the caller's transaction).
  void write_pending();
  /// Marks the row ended (inside the caller's transaction).
  void write_end(TimeUs now_us, const std::string& reason);
  /// After a failed transaction: what was pending is lost; the input codec restarts.
  void discard_pending();
  void add_dropped(std::int64_t n) { summary_.dropped += n; }
  const SessionSummary& summary() const { return summary_; }

 private:
  /// A numeric stream's open chunk: rewritten at every commit until it holds kChunkRows rows,
  /// so a long session has few, large chunks (fast range reads) and every commit is durable.
  struct NumericStream {
    Stream stream;
    ColumnEncoder enc;
    TimeUs t0_us = 0, t1_us = 0;
    std::int64_t chunk_id = 0;       // row of the open chunk, 0 = not written yet
    std::size_t written_rows = 0;    // rows in the stored version
    std::int64_t written_bytes = 0;  // its size
  };
  void touch(TimeUs t);
  void begin_row(NumericStream& s, TimeUs t);
  void write_chunk(Stream stream, TimeUs t0, TimeUs t1, std::size_t rows, std::size_t raw, bool reset,
                   const std::string& data);
  void write_numeric(NumericStream& s);

  sql::Db& db_;
  std::int64_t id_;
  SessionInfo info_;
  SessionSummary summary_;
  InputEncoder inputs_;
  bool inputs_reset_ = false;
  TimeUs inputs_t0_ = 0, inputs_t1_ = 0;
  NumericStream numeric_[kNumericStreams];
  FrameDecoder decoder_;
  std::optional<std::uint32_t> last_seq_;
  std::optional<Vec3> last_pos_;
  int last_haptic_level_ = 0;
};

}  // namespace g2u::storage
