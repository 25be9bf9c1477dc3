// Read side of the session database.
#include "storage/session_store.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "storage/column_codec.hpp"
#include "storage/downsample.hpp"
#include "storage/input_codec.hpp"
#include "storage/retention.hpp"
#include "storage/schema.hpp"
#include "storage/sqlite.hpp"

namespace g2u::storage {
namespace {

using nlohmann::json;

constexpr const char* kSummaryColumns =
    "id, started_unix_ms, ended_unix_ms, start_us, end_us, last_us, glove_id, uav_link, notes, interrupted, "
    "end_reason, frames, frames_lost, distance_m, max_speed_m_s, haptic_warnings, gestures, dropped, bytes";

json summary_of(const sql::Statement& st) {
  const bool live = st.is_null(4);
  const std::int64_t start_us = st.int64(3);
  const std::int64_t end_us = live ? st.int64(5) : st.int64(4);
  json j;
  j["id"] = st.int64(0);
  j["started_unix_ms"] = st.int64(1);
  j["ended_unix_ms"] = live ? json(nullptr) : json(st.int64(2));
  j["started_ms"] = j["started_unix_ms"];  // the dashboard's names (web/src/types.ts)
  j["ended_ms"] = j["ended_unix_ms"];
  j["duration_s"] = static_cast<double>(end_us - start_us) / 1e6;
  j["glove_id"] = st.text(6);
  j["uav_link"] = st.text(7);
  j["notes"] = st.text(8);
  j["interrupted"] = st.int64(9) != 0;
  j["live"] = live;
  j["end_reason"] = st.is_null(10) ? json(nullptr) : json(st.text(10));
  j["frames"] = st.int64(11);
  j["frames_lost"] = st.int64(12);
  j["distance_m"] = st.real(13);
  j["max_speed_m_s"] = st.real(14);
  j["haptic_warnings"] = st.int64(15);
  j["gestures"] = st.int64(16);
  j["dropped"] = st.int64(17);
  j["bytes"] = st.int64(18);
  return j;
}

void put_number(std::ostream& out, double v) {
  if (!std::isfinite(v)) return;  // empty CSV field
  char buf[64];
  // Plain decimals for the usual magnitudes (spreadsheets), shortest round-trip digits always.
  const double a = std::fabs(v);
  const bool fixed = a == 0.0 || (a >= 1e-6 && a < 1e15);
  const auto r = fixed ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed)
                       : std::to_chars(buf, buf + sizeof buf, v);
  out.write(buf, r.ptr - buf);
}

void put_quoted(std::ostream& out, std::string_view s) {
  out << '"';
  for (char c : s) {
    if (c == '"') out << '"';
    out << c;
  }
  out << '"';
}

std::string hex(std::string_view s) {
  static const char* d = "0123456789abcdef";
  std::string h;
  h.reserve(2 * s.size());
  for (char c : s) {
    const auto b = static_cast<unsigned char>(c);
    h.push_back(d[b >> 4]);
    h.push_back(d[b & 15]);
  }
  return h;
}

// One numeric stream's decoded columns over a time range.
struct StreamData {
  std::vector<std::int64_t> t;
  std::map<std::size_t, std::vector<double>> cols;
};

}  // namespace

SessionStore::SessionStore(const std::string& db_path) : db_(open_database(db_path)) {
  db_->exec("PRAGMA mmap_size = 268435456");  // reads of a long session stay in memory-mapped pages
}

SessionStore::~SessionStore() = default;

bool SessionStore::exists(std::int64_t id) const {
  sql::Statement st(*db_, "SELECT 1 FROM sessions WHERE id = ?1");
  st.bind(1, id);
  return st.step();
}

template <class F>
void SessionStore::for_each_chunk(std::int64_t id, Stream s, std::optional<TimeUs> from_us,
                                  std::optional<TimeUs> to_us, F&& f) const {
  sql::Statement st(*db_,
                    "SELECT rows, raw_bytes, codec_reset, data, t0_us, t1_us FROM chunks WHERE session_id = "
                    "?1 AND stream = ?2 "
                    "AND t0_us <= ?3 AND t1_us >= ?4 ORDER BY id");
  st.bind(1, id).bind(2, static_cast<int>(s));
  st.bind(3, to_us.value_or(std::numeric_limits<std::int64_t>::max()));
  st.bind(4, from_us.value_or(std::numeric_limits<std::int64_t>::min()));
  while (st.step()) {
    const bool inside = (!from_us || st.int64(4) >= *from_us) && (!to_us || st.int64(5) <= *to_us);
    f(static_cast<std::size_t>(st.int64(1)), st.int64(2) != 0, st.blob(3), inside);
  }
}

json SessionStore::list() const {
  std::lock_guard lk(m_);
  json out = json::array();
  sql::Statement st(*db_, std::string("SELECT ") + kSummaryColumns +
                              " FROM sessions ORDER BY started_unix_ms DESC, id DESC");
  while (st.step()) out.push_back(summary_of(st));
  return out;
}

std::optional<json> SessionStore::get(std::int64_t id) const {
  std::lock_guard lk(m_);
  sql::Statement st(*db_, std::string("SELECT ") + kSummaryColumns +
                              ", config_json, software_version FROM sessions WHERE id = ?1");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  json j = summary_of(st);
  const std::int64_t start_us = st.int64(3);
  j["config"] = json::parse(st.text(19), nullptr, false);
  if (j["config"].is_discarded()) j["config"] = st.text(19);
  j["software_version"] = st.text(20);

  json streams = json::object();
  sql::Statement cs(*db_, "SELECT stream, sum(rows) FROM chunks WHERE session_id = ?1 GROUP BY stream");
  cs.bind(1, id);
  std::vector<Stream> present;
  while (cs.step()) {
    const auto s = static_cast<Stream>(cs.int64(0));
    streams[to_string(s)] = cs.int64(1);
    present.push_back(s);
  }
  j["streams"] = streams;
  json names = json::array();
  for (const SeriesSpec& sp : series_specs()) {
    if (std::find(present.begin(), present.end(), sp.stream) != present.end()) names.push_back(sp.name);
  }
  j["series_names"] = names;

  json events = json::array();
  sql::Statement es(
      *db_, "SELECT t_us, kind, json FROM events WHERE session_id = ?1 ORDER BY t_us, id LIMIT 20000");
  es.bind(1, id);
  while (es.step()) {
    json e = json::parse(es.text(2), nullptr, false);
    if (!e.is_object()) e = json{{"data", es.text(2)}};
    e.erase("type");
    e["kind"] = es.text(1);
    e["t_s"] = static_cast<double>(es.int64(0) - start_us) / 1e6;
    events.push_back(std::move(e));
  }
  j["events"] = events;
  return j;
}

std::optional<SessionInfo> SessionStore::info(std::int64_t id) const {
  std::lock_guard lk(m_);
  sql::Statement st(
      *db_,
      "SELECT glove_id, uav_link, config_json, software_version, started_unix_ms, start_us, notes, "
      "start_state FROM sessions WHERE id = ?1");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  return SessionInfo{st.text(0),  st.text(1),  st.text(2), st.text(3),
                     st.int64(4), st.int64(5), st.text(6), std::string(st.blob(7))};
}

bool SessionStore::remove(std::int64_t id) {
  std::lock_guard lk(m_);
  sql::Statement st(*db_, "SELECT end_us IS NULL FROM sessions WHERE id = ?1");
  st.bind(1, id);
  if (!st.step() || st.int64(0) != 0) return false;
  st.reset();
  return delete_session(*db_, id);
}

bool SessionStore::set_notes(std::int64_t id, const std::string& notes) {
  std::lock_guard lk(m_);
  sql::Statement st(*db_, "UPDATE sessions SET notes = ?2 WHERE id = ?1");
  st.bind(1, id).bind_text(2, notes).run();
  return db_->changes() > 0;
}

std::vector<std::string> SessionStore::series_names() {
  std::vector<std::string> n;
  for (const SeriesSpec& s : series_specs()) n.push_back(s.name);
  return n;
}

std::optional<json> SessionStore::series(std::int64_t id, const std::vector<std::string>& names,
                                         std::optional<double> from_s, std::optional<double> to_s,
                                         std::size_t max_points) const {
  std::vector<const SeriesSpec*> specs;
  for (const std::string& n : names) {
    const SeriesSpec* s = find_series(n);
    if (!s) throw std::invalid_argument("unknown series \"" + n + "\"");
    specs.push_back(s);
  }
  std::lock_guard lk(m_);
  sql::Statement st(*db_, "SELECT start_us FROM sessions WHERE id = ?1");
  st.bind(1, id);
  if (!st.step()) return std::nullopt;
  const std::int64_t start_us = st.int64(0);
  std::optional<TimeUs> from_us, to_us;
  if (from_s) from_us = start_us + static_cast<TimeUs>(std::floor(*from_s * 1e6));
  if (to_s) to_us = start_us + static_cast<TimeUs>(std::ceil(*to_s * 1e6));

  // Decode the needed columns of each stream over the range.
  std::map<Stream, StreamData> data;
  for (const SeriesSpec* s : specs) {
    data[s->stream].cols[s->column];
    if (s->mask_column >= 0) data[s->stream].cols[static_cast<std::size_t>(s->mask_column)];
  }
  std::size_t total_rows = 0;
  for (auto& [stream, sd] : data) {
    const auto cols = columns_of(stream);
    // Only the header and the needed columns are read from each chunk (incremental blob I/O).
    std::vector<std::pair<std::int64_t, bool>> chunk_ids;
    {
      sql::Statement cq(
          *db_,
          "SELECT id, t0_us >= ?3 AND t1_us <= ?4 FROM chunks WHERE session_id = ?1 AND stream = ?2 "
          "AND t0_us <= ?4 AND t1_us >= ?3 ORDER BY id");
      cq.bind(1, id).bind(2, static_cast<int>(stream));
      cq.bind(3, from_us.value_or(std::numeric_limits<std::int64_t>::min()));
      cq.bind(4, to_us.value_or(std::numeric_limits<std::int64_t>::max()));
      while (cq.step()) chunk_ids.emplace_back(cq.int64(0), cq.int64(1) != 0);
    }
    std::vector<std::string> parts(cols.size());
    std::string head;
    for (const auto& [chunk_id, inside] : chunk_ids) {
      sql::Blob blob(*db_, "chunks", "data", chunk_id);
      head.clear();
      blob.read(0, std::min<std::size_t>(blob.size(), 16 + 10 * cols.size()), head);
      const auto layout = parse_layout(head, cols.size());
      if (!layout) throw std::runtime_error("malformed chunk header");
      for (auto& p : parts) p.clear();
      blob.read(layout->offset[0], layout->size[0], parts[0]);
      for (auto& [c, v] : sd.cols) blob.read(layout->offset[c], layout->size[c], parts[c]);
      const std::string sparse = sparse_block(*layout, parts);
      ColumnDecoder d(cols, sparse);
      const std::size_t first = sd.t.size();
      d.read_i64(0, sd.t);
      for (auto& [c, v] : sd.cols) d.read_f64(c, v);
      if (inside) continue;
      // Trim rows outside the range (chunks overlap its ends).
      std::size_t w = first;
      for (std::size_t r = first; r < sd.t.size(); ++r) {
        if ((from_us && sd.t[r] < *from_us) || (to_us && sd.t[r] > *to_us)) continue;
        sd.t[w] = sd.t[r];
        for (auto& [c, v] : sd.cols) v[w] = v[r];
        ++w;
      }
      sd.t.resize(w);
      for (auto& [c, v] : sd.cols) v.resize(w);
    }
    total_rows += sd.t.size();
  }
  // Apply masks (e.g. an absent finger reads null).
  std::map<const SeriesSpec*, std::vector<double>> values;
  for (const SeriesSpec* s : specs) {
    StreamData& sd = data[s->stream];
    std::vector<double> v = sd.cols[s->column];
    if (s->scale != 1.0) {
      for (double& x : v) x *= s->scale;
    }
    if (s->mask_column >= 0) {
      const auto& mask = sd.cols[static_cast<std::size_t>(s->mask_column)];
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (((static_cast<std::int64_t>(mask[i]) >> s->mask_bit) & 1) == 0) v[i] = std::nan("");
      }
    }
    values[s] = std::move(v);
  }
  // Downsample each stream so that the union stays within max_points.
  const bool down = max_points > 0 && total_rows > max_points;
  const std::size_t buckets =
      down ? std::max<std::size_t>(1, max_points / (2 * std::max<std::size_t>(1, specs.size()))) : 0;
  std::map<std::int64_t, std::vector<std::pair<const SeriesSpec*, double>>> rows;  // t_us -> values
  for (auto& [stream, sd] : data) {
    std::vector<const std::vector<double>*> cols;
    std::vector<const SeriesSpec*> mine;
    for (const SeriesSpec* s : specs) {
      if (s->stream != stream) continue;
      cols.push_back(&values[s]);
      mine.push_back(s);
    }
    for (std::size_t r : minmax_rows(sd.t, cols, buckets)) {
      auto& row = rows[sd.t[r]];
      for (std::size_t k = 0; k < mine.size(); ++k) row.emplace_back(mine[k], (*cols[k])[r]);
    }
  }
  json t_s = json::array();
  std::map<const SeriesSpec*, json> out_cols;
  for (const SeriesSpec* s : specs) out_cols[s] = json::array();
  for (const auto& [t_us, vals] : rows) {
    t_s.push_back(static_cast<double>(t_us - start_us) / 1e6);
    for (const SeriesSpec* s : specs) {
      double v = std::nan("");
      for (const auto& [sp, x] : vals) {
        if (sp == s) v = x;
      }
      out_cols[s].push_back(std::isfinite(v) ? json(v) : json(nullptr));
    }
  }
  json series = json::object();
  for (const SeriesSpec* s : specs) series[s->name] = std::move(out_cols[s]);
  return json{{"t_s", std::move(t_s)}, {"series", std::move(series)}, {"downsampled", down}};
}

std::vector<std::string> SessionStore::export_streams() {
  return {"inputs", "estimates", "commands", "telemetry", "haptics", "events"};
}

bool SessionStore::export_csv(std::int64_t id, const std::string& stream, std::ostream& out) const {
  const auto s = stream_from_string(stream);
  if (!s && stream != "events") throw std::invalid_argument("unknown stream \"" + stream + "\"");
  std::lock_guard lk(m_);
  sql::Statement st(*db_, "SELECT start_us FROM sessions WHERE id = ?1");
  st.bind(1, id);
  if (!st.step()) return false;
  const std::int64_t start_us = st.int64(0);
  auto t_s = [&](std::int64_t t) { put_number(out, static_cast<double>(t - start_us) / 1e6); };
  if (stream == "events") {
    out << "t_s,t_us,kind,json\n";
    sql::Statement es(*db_, "SELECT t_us, kind, json FROM events WHERE session_id = ?1 ORDER BY t_us, id");
    es.bind(1, id);
    while (es.step()) {
      t_s(es.int64(0));
      out << ',' << es.int64(0) << ',' << es.text(1) << ',';
      put_quoted(out, es.text(2));
      out << '\n';
    }
    return true;
  }
  if (*s == Stream::inputs) {
    out << "t_s,now_us,kind,payload\n";
    InputDecoder dec;
    std::vector<InputRow> rows;
    for_each_chunk(id, Stream::inputs, std::nullopt, std::nullopt,
                   [&](std::size_t raw, bool reset, std::string_view blob, bool) {
                     if (reset) dec = InputDecoder{};
                     rows.clear();
                     dec.decode_chunk(blob, raw, rows);
                     for (const InputRow& r : rows) {
                       t_s(r.now_us);
                       out << ',' << r.now_us << ',' << to_string(r.kind) << ',';
                       if (r.kind == InputKind::telemetry)
                         out << hex(r.payload);  // binary: see the telemetry stream
                       else
                         put_quoted(out, r.payload);
                       out << '\n';
                     }
                   });
    return true;
  }
  const auto cols = columns_of(*s);
  out << "t_s";
  for (const ColSpec& c : cols) out << ',' << c.name;
  out << '\n';
  for_each_chunk(id, *s, std::nullopt, std::nullopt, [&](std::size_t, bool, std::string_view blob, bool) {
    ColumnDecoder d(cols, blob);
    std::vector<std::int64_t> t;
    d.read_i64(0, t);
    std::vector<std::vector<double>> num(cols.size());
    std::vector<std::vector<std::string>> txt(cols.size());
    for (std::size_t c = 1; c < cols.size(); ++c) {
      if (cols[c].type == ColType::text)
        d.read_text(c, txt[c]);
      else
        d.read_f64(c, num[c]);
    }
    for (std::size_t r = 0; r < d.rows(); ++r) {
      t_s(t[r]);
      out << ',' << t[r];
      for (std::size_t c = 1; c < cols.size(); ++c) {
        out << ',';
        if (cols[c].type == ColType::text)
          put_quoted(out, txt[c][r]);
        else
          put_number(out, num[c][r]);
      }
      out << '\n';
    }
  });
  return true;
}

std::vector<InputRow> SessionStore::inputs(std::int64_t id) const {
  std::lock_guard lk(m_);
  std::vector<InputRow> rows;
  InputDecoder dec;
  for_each_chunk(id, Stream::inputs, std::nullopt, std::nullopt,
                 [&](std::size_t raw, bool reset, std::string_view blob, bool) {
                   if (reset) dec = InputDecoder{};
                   dec.decode_chunk(blob, raw, rows);
                 });
  return rows;
}

std::vector<CommandRow> SessionStore::commands(std::int64_t id) const {
  std::lock_guard lk(m_);
  std::vector<CommandRow> rows;
  for_each_chunk(id, Stream::command, std::nullopt, std::nullopt,
                 [&](std::size_t, bool, std::string_view blob, bool) {
                   decode_commands(ColumnDecoder(columns_of(Stream::command), blob), rows);
                 });
  return rows;
}

std::vector<HapticRow> SessionStore::haptics(std::int64_t id) const {
  std::lock_guard lk(m_);
  std::vector<HapticRow> rows;
  for_each_chunk(id, Stream::haptic, std::nullopt, std::nullopt,
                 [&](std::size_t, bool, std::string_view blob, bool) {
                   decode_haptics(ColumnDecoder(columns_of(Stream::haptic), blob), rows);
                 });
  return rows;
}

}  // namespace g2u::storage
