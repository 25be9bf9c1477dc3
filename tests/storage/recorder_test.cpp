// Recorder and SessionStore on real SQLite files: schema, start-up errors, a recorded session read
// back exactly, drops, summaries, series, export, notes, delete, retention, profiles, crash.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "storage/profile_store.hpp"
#include "storage/recorder.hpp"
#include "storage/session_store.hpp"
#include "storage/storage_test_util.hpp"
#include "storage/telemetry_pack.hpp"

namespace g2u::storage {
namespace {

using test::TempDir;

// Raw sqlite access for checks independent of the code under test.
std::int64_t query_int(const std::string& path, const std::string& sql) {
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
std::string query_text(const std::string& path, const std::string& sql) {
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

SessionInfo info(TimeUs start_us = 1'000'000) {
  return SessionInfo{
      "G2U-01", "sim", R"({"haptic":{"speed_thresholds_m_s":[1.5,2.5,3.5]}})", "0.1.0", 1'700'000'000'000,
      start_us, ""};
}

std::string error_of(const std::string& path) {
  try {
    Recorder r(path);
  } catch (const StartupError& e) {
    return e.what();
  }
  return "";
}

TEST(Schema, NewDatabaseHasVersionMetaWalAndIndexes) {
  TempDir dir;
  const std::string db = dir.file("deep/er/g2u.db");  // the directories do not exist yet
  { Recorder r(db); }
  EXPECT_EQ(query_int(db, "PRAGMA user_version"), 2);
  EXPECT_EQ(query_text(db, "SELECT value FROM meta WHERE key = 'schema_version'"), "2");
  EXPECT_EQ(query_text(db, "PRAGMA journal_mode"), "wal");
  EXPECT_EQ(query_int(db, "SELECT count(*) FROM sqlite_master WHERE name = 'chunks_by_time'"), 1);
  EXPECT_EQ(query_int(db, "PRAGMA auto_vacuum"), 2);  // incremental
  { Recorder again(db); }                             // reopening migrates nothing and keeps the version
  EXPECT_EQ(query_int(db, "PRAGMA user_version"), 2);
}

TEST(Schema, VersionOneDatabaseGainsTheStartStateColumn) {
  TempDir dir;
  const std::string db = dir.file("g2u.db");
  { Recorder r(db); }
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(h, "ALTER TABLE sessions DROP COLUMN start_state; PRAGMA user_version = 1", nullptr,
                         nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(h);
  EXPECT_EQ(query_int(db, "SELECT count(*) FROM pragma_table_info('sessions') WHERE name = 'start_state'"),
            0);
  { Recorder again(db); }
  EXPECT_EQ(query_int(db, "PRAGMA user_version"), 2);
  EXPECT_EQ(query_int(db, "SELECT count(*) FROM pragma_table_info('sessions') WHERE name = 'start_state'"),
            1);
}

TEST(Schema, NewerSchemaIsRefusedNamingThePath) {
  TempDir dir;
  const std::string db = dir.file("g2u.db");
  { Recorder r(db); }
  sqlite3* h = nullptr;
  sqlite3_open(db.c_str(), &h);
  sqlite3_exec(h, "PRAGMA user_version = 7", nullptr, nullptr, nullptr);
  sqlite3_close(h);
  const std::string e = error_of(db);
  EXPECT_NE(e.find(db), std::string::npos) << e;
  EXPECT_NE(e.find("newer"), std::string::npos) << e;
  EXPECT_NE(e.find("upgrade g2u"), std::string::npos) << e;
}

TEST(StartupErrors, CorruptReadOnlyLockedAndUncreatableDirectory) {
  TempDir dir;
  const std::string junk = dir.file("junk.db");
  std::ofstream(junk) << std::string(8192, 'x');
  std::string e = error_of(junk);
  EXPECT_NE(e.find(junk), std::string::npos) << e;
  EXPECT_NE(e.find("not a g2u session database"), std::string::npos) << e;

  const std::string ro = dir.file("ro.db");
  { Recorder r(ro); }
  ::chmod(ro.c_str(), 0444);
  e = error_of(ro);
  EXPECT_NE(e.find(ro), std::string::npos) << e;
  EXPECT_NE(e.find("read-only"), std::string::npos) << e;

  const std::string locked = dir.file("locked.db");
  Recorder holder(locked);
  e = error_of(locked);
  EXPECT_NE(e.find("is another g2u serve running?"), std::string::npos) << e;
  EXPECT_NE(e.find(locked), std::string::npos) << e;

  const std::string blocker = dir.file("a_file");
  std::ofstream(blocker) << "x";
  e = error_of(blocker + "/sub/g2u.db");  // a parent is a regular file
  EXPECT_NE(e.find("cannot create the directory"), std::string::npos) << e;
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

Synthetic record_session(Recorder& r, int frames, TimeUs start_us = 1'000'000) {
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

TEST(Recorder, SessionReadsBackExactlyWithSummary) {
  TempDir dir;
  const std::string db = dir.file("g2u.db");
  Synthetic s;
  std::int64_t id = 0;
  {
    Recorder r(db);
    s = record_session(r, 6000);  // 30 s at 200 Hz
    id = *r.session_id();
    r.end_session(1'000'000 + 30'500'000, "stop");
    r.flush();
    const RecorderStats st = r.stats();
    EXPECT_EQ(st.dropped, 0u);
    EXPECT_EQ(st.written, st.enqueued);
    EXPECT_TRUE(st.healthy);
    EXPECT_GT(st.batches, 0u);
  }
  SessionStore store(db);
  const std::vector<InputRow> in = store.inputs(id);
  ASSERT_EQ(in.size(), s.inputs.size());
  for (std::size_t i = 0; i < in.size(); ++i) {
    ASSERT_EQ(in[i].kind, s.inputs[i].kind) << i;
    ASSERT_EQ(in[i].now_us, s.inputs[i].now_us) << i;
    ASSERT_EQ(in[i].payload, s.inputs[i].payload) << i;
  }
  const auto cmds = store.commands(id);
  ASSERT_EQ(cmds.size(), s.commands.size());
  for (std::size_t i = 0; i < cmds.size(); ++i) {
    ASSERT_EQ(cmds[i].now_us, s.commands[i].now_us);
    ASSERT_EQ(cmds[i].command.forward_m_s, s.commands[i].command.forward_m_s);
    ASSERT_EQ(cmds[i].command.yaw_rate_deg_s, s.commands[i].command.yaw_rate_deg_s);
    ASSERT_EQ(cmds[i].command.now_us, s.commands[i].command.now_us);
    ASSERT_EQ(cmds[i].command.motion_enabled, s.commands[i].command.motion_enabled);
  }
  const auto hap = store.haptics(id);
  ASSERT_EQ(hap.size(), s.haptics.size());
  for (std::size_t i = 0; i < hap.size(); ++i) {
    EXPECT_EQ(hap[i].cue.level, s.haptics[i].cue.level);
    EXPECT_EQ(hap[i].cue.intensity, s.haptics[i].cue.intensity);
  }
  const auto list = store.list();
  ASSERT_EQ(list.size(), 1u);
  const auto& j = list[0];
  EXPECT_EQ(j["id"], id);
  EXPECT_EQ(j["frames"], 6000);
  EXPECT_EQ(j["frames_lost"], s.lost);
  EXPECT_EQ(j["gestures"], s.gestures);
  EXPECT_EQ(j["haptic_warnings"], s.haptic_rises);
  EXPECT_NEAR(j["distance_m"].get<double>(), s.distance, 1e-9);
  EXPECT_NEAR(j["max_speed_m_s"].get<double>(), s.max_speed, 1e-12);
  EXPECT_NEAR(j["duration_s"].get<double>(), 30.5, 1e-9);
  EXPECT_EQ(j["end_reason"], "stop");
  EXPECT_EQ(j["interrupted"], false);
  EXPECT_EQ(j["live"], false);
  EXPECT_EQ(j["glove_id"], "G2U-01");
  EXPECT_EQ(j["ended_unix_ms"], 1'700'000'000'000 + 30'500);

  const auto detail = store.get(id);
  ASSERT_TRUE(detail);
  EXPECT_EQ((*detail)["config"]["haptic"]["speed_thresholds_m_s"][1], 2.5);
  EXPECT_EQ((*detail)["software_version"], "0.1.0");
  EXPECT_EQ((*detail)["events"].size(), static_cast<std::size_t>(s.gestures));
  EXPECT_EQ((*detail)["events"][0]["gesture"], "gripper_close");
  EXPECT_NEAR((*detail)["events"][0]["t_s"].get<double>(), 150 * 0.005 + 0.0002, 1e-9);
  const auto& names = (*detail)["series_names"];
  EXPECT_NE(std::find(names.begin(), names.end(), "uav.ground_speed_m_s"), names.end());
  EXPECT_FALSE(store.get(id + 1));
}

TEST(Recorder, FullQueueDropsAreCountedNeverSilent) {
  TempDir dir;
  RecorderOptions o;
  o.queue_capacity = 100;
  o.flush_interval_ms = 60'000;  // the writer sleeps: the queue fills
  o.batch_max_rows = 1'000'000;
  Recorder r(dir.file("g2u.db"), o);
  EXPECT_FALSE(r.command(1, FlightCommand{}));  // no session yet
  EXPECT_EQ(r.stats().no_session, 1u);
  EXPECT_EQ(r.stats().dropped, 0u);
  r.begin_session(info());
  int accepted = 0;
  for (int i = 0; i < 250; ++i) accepted += r.command(1'000'000 + i, FlightCommand{}) ? 1 : 0;
  EXPECT_EQ(accepted, 100);
  RecorderStats st = r.stats();
  EXPECT_EQ(st.dropped, 150u);
  EXPECT_EQ(st.enqueued, 100u);
  EXPECT_EQ(st.queue_high_water, 100u);
  r.flush();
  st = r.stats();
  EXPECT_EQ(st.written, 100u);
  EXPECT_EQ(st.queue_depth, 0u);
  const auto id = *r.session_id();
  r.end_session(2'000'000, "stop");
  r.flush();
  SessionStore store(r.path());
  EXPECT_EQ(store.commands(id).size(), 100u);
  EXPECT_EQ(store.list()[0]["dropped"], 150);  // the session says it is incomplete
}

TEST(Recorder, InterruptedSessionIsClosedAtTheNextOpen) {
  TempDir dir;
  const std::string db = dir.file("g2u.db");
  std::int64_t id = 0;
  {
    Recorder r(db);
    id = r.begin_session(info());
    for (int i = 0; i < 100; ++i) r.command(1'000'000 + 10'000 * i, FlightCommand{});
    r.flush();
    // Simulate a crash: the end is never written (copy the files while the session is open).
    std::filesystem::copy_file(db, dir.file("crash.db"));
    std::filesystem::copy_file(db + "-wal", dir.file("crash.db-wal"));
  }
  const std::string crash = dir.file("crash.db");
  {
    SessionStore before(crash);
    EXPECT_EQ(before.list()[0]["live"], true);
    EXPECT_FALSE(before.remove(id));  // never the running one
  }
  { Recorder reopened(crash); }
  SessionStore store(crash);
  const auto j = store.list()[0];
  EXPECT_EQ(j["interrupted"], true);
  EXPECT_EQ(j["end_reason"], "interrupted");
  EXPECT_EQ(j["live"], false);
  EXPECT_NEAR(j["duration_s"].get<double>(), 0.99, 1e-9);  // ended at the last recorded row
}

TEST(SessionStore, SeriesRangeDownsamplingAndNulls) {
  TempDir dir;
  const std::string db = dir.file("g2u.db");
  std::int64_t id = 0;
  {
    Recorder r(db);
    record_session(r, 4000);  // 20 s
    id = *r.session_id();
    r.end_session(21'000'000, "stop");
  }
  SessionStore store(db);
  // Full resolution over [5, 6] s: 200 estimates, every 5 ms.
  auto j = store.series(id, {"hand.tilt_forward_deg"}, 5.0, 6.0, 10000);
  ASSERT_TRUE(j);
  const auto& t = (*j)["t_s"];
  ASSERT_EQ(t.size(), 200u);
  EXPECT_GE(t.front().get<double>(), 5.0);
  EXPECT_LE(t.back().get<double>(), 6.0);
  EXPECT_EQ((*j)["downsampled"], false);
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double ts = t[i].get<double>();
    const double expect = 20.0 * std::sin(0.7 * (ts - 0.0002));
    EXPECT_NEAR((*j)["series"]["hand.tilt_forward_deg"][i].get<double>(), expect, 1e-4);
  }
  // Two streams, downsampled: within budget, sorted time, extremes of the whole range kept.
  j = store.series(id, {"hand.tilt_forward_deg", "uav.north_m", "finger.little.flex_deg"}, std::nullopt,
                   std::nullopt, 300);
  ASSERT_TRUE(j);
  EXPECT_EQ((*j)["downsampled"], true);
  const auto& tt = (*j)["t_s"];
  EXPECT_LE(tt.size(), 300u);
  EXPECT_TRUE(std::is_sorted(tt.begin(), tt.end()));
  double hi = -1e9, lo = 1e9;
  for (const auto& v : (*j)["series"]["hand.tilt_forward_deg"]) {
    if (v.is_null()) continue;
    hi = std::max(hi, v.get<double>());
    lo = std::min(lo, v.get<double>());
  }
  auto full = store.series(id, {"hand.tilt_forward_deg"}, std::nullopt, std::nullopt, 0);
  double fhi = -1e9, flo = 1e9;
  for (const auto& v : (*full)["series"]["hand.tilt_forward_deg"]) {
    fhi = std::max(fhi, v.get<double>());
    flo = std::min(flo, v.get<double>());
  }
  EXPECT_EQ(hi, fhi);
  EXPECT_EQ(lo, flo);
  for (const auto& v : (*j)["series"]["finger.little.flex_deg"]) EXPECT_TRUE(v.is_null());  // absent finger
  // The dashboard's aliases: pos_d is minus the altitude, command.* is cmd.*.
  j = store.series(id, {"uav.pos_d_m", "uav.altitude_m", "command.forward_m_s", "cmd.forward_m_s"}, 2.0, 3.0,
                   0);
  ASSERT_TRUE(j);
  ASSERT_FALSE((*j)["t_s"].empty());
  for (std::size_t i = 0; i < (*j)["t_s"].size(); ++i) {
    const auto& sr = (*j)["series"];
    if (!sr["uav.altitude_m"][i].is_null()) {
      EXPECT_EQ(sr["uav.pos_d_m"][i].get<double>(), -sr["uav.altitude_m"][i].get<double>());
    }
    EXPECT_EQ(sr["command.forward_m_s"][i], sr["cmd.forward_m_s"][i]);
  }
  EXPECT_THROW(store.series(id, {"no.such"}, std::nullopt, std::nullopt, 10), std::invalid_argument);
  EXPECT_FALSE(store.series(id + 5, {"hand.tilt_forward_deg"}, std::nullopt, std::nullopt, 10));
}

TEST(SessionStore, ExportCsvNotesDelete) {
  TempDir dir;
  const std::string db = dir.file("g2u.db");
  std::int64_t a = 0, b = 0;
  {
    Recorder r(db);
    record_session(r, 400);
    a = *r.session_id();
    r.end_session(3'000'000, "stop");
    record_session(r, 200, 5'000'000);
    b = *r.session_id();
    r.end_session(7'000'000, "stop");
  }
  SessionStore store(db);
  std::ostringstream cmd;
  ASSERT_TRUE(store.export_csv(a, "commands", cmd));
  std::istringstream lines(cmd.str());
  std::string header, first;
  std::getline(lines, header);
  std::getline(lines, first);
  EXPECT_EQ(header,
            "t_s,t_us,cmd_now_offset_us,forward_m_s,right_m_s,down_m_s,yaw_rate_deg_s,altitude_target_m,"
            "gripper,flags");
  EXPECT_EQ(first.substr(0, first.find(',', first.find(',') + 1)), "0.0002,1000200");
  const std::string cmd_csv = cmd.str();
  EXPECT_EQ(std::count(cmd_csv.begin(), cmd_csv.end(), '\n'), 401);
  std::ostringstream in;
  ASSERT_TRUE(store.export_csv(a, "inputs", in));
  EXPECT_NE(in.str().find("glove_datagram,\"{\"\"v\"\":1"), std::string::npos);
  for (const std::string& s : SessionStore::export_streams()) {
    std::ostringstream o;
    EXPECT_TRUE(store.export_csv(a, s, o)) << s;
    EXPECT_GT(o.str().size(), 10u) << s;
  }
  std::ostringstream none;
  EXPECT_THROW(store.export_csv(a, "nope", none), std::invalid_argument);
  EXPECT_FALSE(store.export_csv(99, "commands", none));

  EXPECT_TRUE(store.set_notes(a, "gusty, second battery"));
  EXPECT_FALSE(store.set_notes(99, "x"));
  EXPECT_EQ((*store.get(a))["notes"], "gusty, second battery");
  EXPECT_TRUE(store.remove(a));
  EXPECT_FALSE(store.remove(a));
  EXPECT_FALSE(store.get(a));
  EXPECT_TRUE(store.get(b));
  EXPECT_EQ(query_int(db, "SELECT count(*) FROM chunks WHERE session_id = " + std::to_string(a)), 0);
  EXPECT_EQ(query_int(db, "SELECT count(*) FROM events WHERE session_id = " + std::to_string(a)), 0);
  EXPECT_GT(query_int(db, "SELECT count(*) FROM chunks WHERE session_id = " + std::to_string(b)), 0);
}

TEST(Retention, SizeLimitRemovesOldestFinishedNeverTheRunning) {
  TempDir dir;
  const std::string db = dir.file("g2u.db");
  RecorderOptions o;
  {
    Recorder r(db, o);
    for (int k = 0; k < 4; ++k) {
      record_session(r, 1000, 1'000'000 + k * 100'000'000LL);  // same wall start: ids break the tie
      r.end_session(6'000'000 + k * 100'000'000LL, "stop");
    }
  }
  ASSERT_EQ(SessionStore(db).list().size(), 4u);
  const std::int64_t size_all =
      query_int(db, "SELECT page_count * page_size FROM pragma_page_count, pragma_page_size");
  o.retention_max_bytes = size_all / 2;
  {
    Recorder r(db, o);  // retention runs at start
    SessionInfo si = info(9'000'000'000);
    si.started_unix_ms += 60'000;
    const std::int64_t running = r.begin_session(si);
    r.command(9'000'000'100, FlightCommand{});
    r.flush();
    const auto kept = SessionStore(db).list();  // newest first
    EXPECT_GT(r.stats().sessions_removed, 0u);
    ASSERT_GE(kept.size(), 2u);
    ASSERT_LE(kept.size(), 3u);
    EXPECT_EQ(kept[0]["id"], running);
    EXPECT_EQ(kept[1]["id"], 4);  // the newest finished one survives; the oldest went first
    if (kept.size() == 3) {
      EXPECT_EQ(kept[2]["id"], 3);
    }
    EXPECT_LT(query_int(db, "SELECT page_count * page_size FROM pragma_page_count, pragma_page_size"),
              size_all);
    // Even a limit nothing can meet never touches the running session.
    RecorderOptions tiny;
    tiny.retention_max_bytes = 1;
    o = tiny;
  }
  {
    Recorder r(db, o);  // the session closed at shutdown is finished now: it goes too
    EXPECT_EQ(SessionStore(db).list().size(), 0u);
    r.begin_session(info());
    r.command(1'000'001, FlightCommand{});
    r.flush();
    r.end_session(2'000'000, "stop");  // retention after a session end
    r.begin_session(info(3'000'000));
    r.flush();
    const auto left = SessionStore(db).list();
    ASSERT_EQ(left.size(), 1u);
    EXPECT_EQ(left[0]["live"], true);
  }
  EXPECT_EQ(query_text(db, "PRAGMA integrity_check"), "ok");
}

TEST(Retention, AgeLimit) {
  TempDir dir;
  const std::string db = dir.file("g2u.db");
  {
    Recorder r(db);
    SessionInfo old = info();
    old.started_unix_ms = 1000;  // 1970
    r.begin_session(old);
    r.end_session(2'000'000, "stop");
    SessionInfo now = info();
    now.started_unix_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                              std::chrono::system_clock::now().time_since_epoch())
                              .count();
    r.begin_session(now);
    r.end_session(2'000'000, "stop");
  }
  RecorderOptions o;
  o.retention_max_age_days = 30;
  { Recorder r(db, o); }
  const auto list = SessionStore(db).list();
  ASSERT_EQ(list.size(), 1u);
  EXPECT_GT(list[0]["started_unix_ms"].get<std::int64_t>(), 1000);
}

TEST(Profiles, SaveLoadAndOneTimeImport) {
  TempDir dir;
  const std::string db = dir.file("g2u.db");
  ProfileStore p(db);
  EXPECT_FALSE(p.load_profile("alice"));
  p.save_profile("alice", {{"gyro_bias_deg_s", {0.1, 0.2, 0.3}}});
  EXPECT_EQ((*p.load_profile("alice"))["gyro_bias_deg_s"][2], 0.3);
  p.save_profile("alice", {{"gyro_bias_deg_s", {1, 2, 3}}});
  EXPECT_EQ((*p.load_profile("alice"))["gyro_bias_deg_s"][2], 3);

  const std::string file = dir.file("profile.json");
  std::ofstream(file) << R"({"finger_open_deg":[1,2,3,4,5]})";
  EXPECT_TRUE(p.import_profile_file("bob", file));
  EXPECT_EQ((*p.load_profile("bob"))["finger_open_deg"][4], 5);
  p.save_profile("bob", {{"newer", true}});
  EXPECT_FALSE(p.import_profile_file("bob", file));  // once only: the database copy wins
  EXPECT_EQ((*p.load_profile("bob"))["newer"], true);
  EXPECT_FALSE(p.import_profile_file("carol", dir.file("absent.json")));
  const std::string bad = dir.file("bad.json");
  std::ofstream(bad) << "{not json";
  EXPECT_THROW(p.import_profile_file("dave", bad), StartupError);
  EXPECT_EQ(p.operators(), (std::vector<std::string>{"alice", "bob"}));
}

// A child records at 200 Hz and is SIGKILLed mid-session; the parent reopens the file.
TEST(Crash, SigkillMidSessionLosesAtMostTheLastFlushAndIsMarkedInterrupted) {
  TempDir dir;
  const std::string db = dir.file("g2u.db");
  const std::string progress = dir.file("progress");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    RecorderOptions o;
    o.flush_interval_ms = 200;
    Recorder r(db, o);
    r.begin_session(info(0));
    test::DatagramMaker maker(1);
    for (int i = 0;; ++i) {
      const TimeUs now = 5000LL * i;
      r.input(InputKind::glove_datagram, now,
              maker.next(static_cast<std::uint32_t>(i), static_cast<std::uint64_t>(now)));
      r.command(now, test::make_command(now, 0.005 * i));
      if (i % 200 == 199) {  // once a second of session time, say how far we got (after a flush)
        r.flush();
        { std::ofstream(progress + ".tmp", std::ios::trunc) << i + 1 << std::endl; }
        std::filesystem::rename(progress + ".tmp", progress);  // atomic: the parent never reads half a file
      }
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  }
  // Let it run for a few flushes, then kill it with no warning.
  for (int k = 0; k < 400; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(25));
    std::ifstream in(progress);
    int n = 0;
    if (in >> n && n >= 600) break;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(137));  // mid-interval
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  int flushed = 0;
  std::ifstream(progress) >> flushed;
  ASSERT_GE(flushed, 600);

  EXPECT_EQ(query_text(db, "PRAGMA integrity_check"), "ok");
  { Recorder reopened(db); }  // closes the interrupted session
  SessionStore store(db);
  const auto j = store.list().at(0);
  EXPECT_EQ(j["interrupted"], true);
  const auto in = store.inputs(j["id"]);
  // Everything flushed before the last progress mark is there, intact and in order.
  ASSERT_GE(in.size(), static_cast<std::size_t>(flushed));
  test::DatagramMaker maker(1);
  for (std::size_t i = 0; i < in.size(); ++i) {
    ASSERT_EQ(in[i].now_us, 5000LL * static_cast<TimeUs>(i));
    ASSERT_EQ(in[i].payload, maker.next(static_cast<std::uint32_t>(i), 5000ull * i));
  }
  EXPECT_GE(store.commands(j["id"]).size(), static_cast<std::size_t>(flushed));
  EXPECT_NEAR(j["duration_s"].get<double>(), 0.005 * static_cast<double>(in.size() - 1), 0.0051);
}

}  // namespace
}  // namespace g2u::storage
