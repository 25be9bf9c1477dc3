// Writer-thread side of one recorded session.
#include "storage/session_writer.hpp"

#include <algorithm>

namespace g2u::storage {

SessionWriter::SessionWriter(sql::Db& db, std::int64_t id, const SessionInfo& info)
    : db_(db),
      id_(id),
      info_(info),
      numeric_{{Stream::estimate, ColumnEncoder(columns_of(Stream::estimate))},
               {Stream::command, ColumnEncoder(columns_of(Stream::command))},
               {Stream::telemetry, ColumnEncoder(columns_of(Stream::telemetry))},
               {Stream::haptic, ColumnEncoder(columns_of(Stream::haptic))}} {
  summary_.last_us = info.start_us;
}

void SessionWriter::insert_row() {
  sql::Statement st(
      db_,
      "INSERT INTO sessions(id, started_unix_ms, start_us, last_us, glove_id, uav_link, config_json, "
      "software_version, notes, start_state) VALUES(?1, ?2, ?3, ?3, ?4, ?5, ?6, ?7, ?8, ?9)");
  st.bind(1, id_).bind(2, info_.started_unix_ms).bind(3, info_.start_us);
  st.bind_text(4, info_.glove_id).bind_text(5, info_.uav_link);
  st.bind_text(6, info_.config_json.empty() ? std::string("{}") : info_.config_json);
  st.bind_text(7, info_.software_version).bind_text(8, info_.notes);
  if (!info_.start_state.empty()) st.bind_blob(9, info_.start_state);
  st.run();
}

void SessionWriter::touch(TimeUs t) { summary_.last_us = std::max(summary_.last_us, t); }

void SessionWriter::input(InputKind kind, TimeUs now_us, std::string_view payload) {
  if (inputs_.items() == 0) inputs_t0_ = now_us;
  inputs_t0_ = std::min(inputs_t0_, now_us);
  inputs_t1_ = std::max(inputs_t1_, now_us);
  inputs_.add(kind, now_us, payload);
  touch(now_us);
  if (kind != InputKind::glove_datagram) return;
  ++summary_.frames;
  GloveFrame f;
  if (decoder_.decode(payload, f) != RejectReason::none) return;
  if (!info_.glove_id.empty() && f.glove_id != info_.glove_id) return;
  if (last_seq_) {
    const std::uint32_t d = f.seq - *last_seq_;  // wraps
    if (d == 0 || d >= 0x80000000u) return;      // duplicate or late: not a loss, keep the newest
    summary_.frames_lost += d - 1;
  }
  last_seq_ = f.seq;
}

void SessionWriter::begin_row(NumericStream& s, TimeUs t) {
  if (s.enc.rows() == 0) s.t0_us = s.t1_us = t;
  s.t0_us = std::min(s.t0_us, t);
  s.t1_us = std::max(s.t1_us, t);
  touch(t);
}

void SessionWriter::estimate(TimeUs now_us, const HandPose& p) {
  NumericStream& s = numeric_[0];
  begin_row(s, now_us);
  encode_estimate(s.enc, now_us, p);
}

void SessionWriter::command(TimeUs now_us, const FlightCommand& c) {
  NumericStream& s = numeric_[1];
  begin_row(s, now_us);
  encode_command(s.enc, now_us, c);
}

void SessionWriter::telemetry(const Telemetry& t) {
  NumericStream& s = numeric_[2];
  begin_row(s, t.now_us);
  encode_telemetry(s.enc, t);
  if (is_finite(t.pos_ned_m)) {
    if (last_pos_) summary_.distance_m += norm(t.pos_ned_m - *last_pos_);
    last_pos_ = t.pos_ned_m;
  }
  const double v = t.ground_speed_m_s();
  if (std::isfinite(v)) summary_.max_speed_m_s = std::max(summary_.max_speed_m_s, v);
}

void SessionWriter::haptic(TimeUs now_us, const HapticCue& c) {
  NumericStream& s = numeric_[3];
  begin_row(s, now_us);
  encode_haptic(s.enc, now_us, c);
  if (last_haptic_level_ <= 0 && c.level > 0) ++summary_.haptic_warnings;
  last_haptic_level_ = c.level;
}

void SessionWriter::event(TimeUs now_us, std::string_view kind, std::string_view json) {
  sql::Statement st(db_, "INSERT INTO events(session_id, t_us, kind, json) VALUES(?1, ?2, ?3, ?4)");
  st.bind(1, id_).bind(2, now_us).bind_text(3, kind).bind_text(4, json).run();
  if (kind == "gesture") ++summary_.gestures;
  summary_.bytes += static_cast<std::int64_t>(json.size() + kind.size());
  touch(now_us);
}

void SessionWriter::write_chunk(Stream stream, TimeUs t0, TimeUs t1, std::size_t rows, std::size_t raw,
                                bool reset, const std::string& data) {
  sql::Statement st(
      db_,
      "INSERT INTO chunks(session_id, stream, t0_us, t1_us, rows, raw_bytes, codec_reset, data) "
      "VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
  st.bind(1, id_).bind(2, static_cast<int>(stream)).bind(3, t0).bind(4, t1);
  st.bind(5, static_cast<std::int64_t>(rows)).bind(6, static_cast<std::int64_t>(raw)).bind(7, reset ? 1 : 0);
  st.bind_blob(8, data).run();
  summary_.bytes += static_cast<std::int64_t>(data.size());
}

void SessionWriter::write_numeric(NumericStream& s) {
  const std::size_t rows = s.enc.rows();
  if (rows == 0 || rows == s.written_rows) return;
  const std::string block = s.enc.snapshot();
  if (s.chunk_id == 0) {
    write_chunk(s.stream, s.t0_us, s.t1_us, rows, block.size(), false, block);
    s.chunk_id = db_.last_insert_rowid();
  } else {
    sql::Statement st(
        db_, "UPDATE chunks SET t0_us = ?2, t1_us = ?3, rows = ?4, raw_bytes = ?5, data = ?6 WHERE id = ?1");
    st.bind(1, s.chunk_id).bind(2, s.t0_us).bind(3, s.t1_us).bind(4, static_cast<std::int64_t>(rows));
    st.bind(5, static_cast<std::int64_t>(block.size())).bind_blob(6, block).run();
    summary_.bytes += static_cast<std::int64_t>(block.size()) - s.written_bytes;
  }
  s.written_bytes = static_cast<std::int64_t>(block.size());
  s.written_rows = rows;
  if (rows >= kChunkRows) {  // close it: the next row starts a new chunk
    (void)s.enc.finish();
    s.chunk_id = 0;
    s.written_rows = 0;
    s.written_bytes = 0;
  }
}

void SessionWriter::write_pending() {
  if (inputs_.items() > 0) {
    const std::size_t rows = inputs_.items();
    std::size_t raw = 0;
    const std::string z = inputs_.finish_chunk(raw);
    write_chunk(Stream::inputs, inputs_t0_, inputs_t1_, rows, raw, inputs_reset_, z);
    inputs_reset_ = false;
  }
  for (NumericStream& s : numeric_) write_numeric(s);
  sql::Statement st(
      db_,
      "UPDATE sessions SET last_us = ?2, frames = ?3, frames_lost = ?4, distance_m = ?5, "
      "max_speed_m_s = ?6, haptic_warnings = ?7, gestures = ?8, dropped = ?9, bytes = ?10 WHERE id = ?1");
  st.bind(1, id_).bind(2, summary_.last_us).bind(3, summary_.frames).bind(4, summary_.frames_lost);
  st.bind(5, summary_.distance_m).bind(6, summary_.max_speed_m_s).bind(7, summary_.haptic_warnings);
  st.bind(8, summary_.gestures).bind(9, summary_.dropped).bind(10, summary_.bytes).run();
}

void SessionWriter::write_end(TimeUs now_us, const std::string& reason) {
  touch(now_us);
  write_pending();
  sql::Statement st(
      db_,
      "UPDATE sessions SET end_us = ?2, ended_unix_ms = started_unix_ms + (?2 - start_us) / 1000, "
      "end_reason = ?3, last_us = ?2 WHERE id = ?1");
  st.bind(1, id_).bind(2, summary_.last_us).bind_text(3, reason).run();
}

void SessionWriter::discard_pending() {
  inputs_ = InputEncoder{};
  inputs_reset_ = true;
  // The stored versions of the open chunks stay as they were committed; start new ones.
  for (NumericStream& s : numeric_) {
    (void)s.enc.finish();
    s.chunk_id = 0;
    s.written_rows = 0;
    s.written_bytes = 0;
  }
}

}  // namespace g2u::storage
