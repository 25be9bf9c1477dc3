// Helpers for the Recorder and SessionStore tests: raw SQLite queries independent of the code
// under test, a SessionInfo, and a synthetic 200 Hz session recorded through a Recorder.
#pragma once

#include <sqlite3.h>

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "storage/recorder.hpp"
#include "storage/session_store.hpp"
#include "storage/storage_test_util.hpp"
#include "storage/telemetry_pack.hpp"

namespace g2u::storage::test {

// Raw sqlite access for checks independent of the code under test.
inline std::int64_t query_int(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr);
  std::int64_t v = -1;
  if (st && sqlite3_step(st) == SQLITE_ROW) v = sqlite3_column_int64(st, 0);
  sqlite3_finalize(st);
  sqlite3_close(db);
  return v;
}
inline std::string query_text(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr);
  std::string v;
  if (st && sqlite3_step(st) == SQLITE_ROW) v = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
  sqlite3_finalize(st);
  sqlite3_close(db);
  return v;
}

inline SessionInfo info(TimeUs start_us = 1'000'000) {
  return SessionInfo{"G2U-01",
                     "sim",
                     R"({"haptic":{"speed_thresholds_m_s":[1.5,2.5,3.5]}})",
                     "0.1.0",
                     1'700'000'000'000,
                     start_us,
                     "",
                     ""};
}

// A synthetic 200 Hz session: datagrams, estimates, commands, telemetry at 50 Hz, ticks, haptics,
// gestures; returns the inputs it recorded.
struct Synthetic {
  std::vector<InputRow> inputs;
  std::vector<CommandRow> commands;
  std::vector<HapticRow> haptics;
  int haptic_rises = 0;
  int gestures = 0;
  int lost = 0;
  double distance = 0, max_speed = 0;
};

inline Synthetic record_session(Recorder& r, int frames, TimeUs start_us = 1'000'000) {
  Synthetic s;
  test::DatagramMaker maker(9);
  r.begin_session(info(start_us));
  std::optional<Vec3> last_pos;
  int level = 0;
  std::uint32_t seq = 100;
  for (int i = 0; i < frames; ++i) {
    const TimeUs now = start_us + 5000 * i + 200;
    const double t_s = 0.005 * i;
    seq += (i > 0 && i % 500 == 0) ? 3 : 1;  // two frames lost every 500
    if (i > 0 && i % 500 == 0) s.lost += 2;
    const std::string d = maker.next(seq, 7'000'000 + 5000ull * static_cast<std::uint64_t>(i));
    EXPECT_TRUE(r.input(InputKind::glove_datagram, now, d));
    s.inputs.push_back({InputKind::glove_datagram, now, d});
    EXPECT_TRUE(r.estimate(now, test::make_pose(t_s, 7'000'000 + 5000ull * static_cast<std::uint64_t>(i))));
    const FlightCommand c = test::make_command(now, t_s);
    EXPECT_TRUE(r.command(now, c));
    s.commands.push_back({now, c});
    if (i % 4 == 0) {
      const Telemetry t = test::make_telemetry(now + 10, t_s);
      const std::string p = pack_telemetry(t);
      r.input(InputKind::telemetry, t.now_us, p);
      s.inputs.push_back({InputKind::telemetry, t.now_us, p});
      r.telemetry(t);
      if (last_pos) s.distance += norm(t.pos_ned_m - *last_pos);
      last_pos = t.pos_ned_m;
      s.max_speed = std::max(s.max_speed, t.ground_speed_m_s());
      r.input(InputKind::tick, now + 20, {});
      s.inputs.push_back({InputKind::tick, now + 20, {}});
    }
    if (i % 40 == 0) {
      const int new_level = (i / 400) % 2 == 1 ? 1 + (i / 40) % 3 : 0;
      if (level == 0 && new_level > 0) ++s.haptic_rises;
      level = new_level;
      HapticCue cue{new_level, 0.3 * new_level, new_level ? HapticPattern::pulse : HapticPattern::off, 250,
                    600};
      r.haptic(now, cue);
      s.haptics.push_back({now, cue});
    }
    if (i % 300 == 150) {
      r.event(now, "gesture", R"({"type":"event","kind":"gesture","t_ms":1,"gesture":"gripper_close"})");
      ++s.gestures;
    }
  }
  return s;
}

}  // namespace g2u::storage::test
