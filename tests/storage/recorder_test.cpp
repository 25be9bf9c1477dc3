// Recorder on real SQLite files: schema, start-up errors, a recorded session read back exactly,
// drops, an interrupted session, a crash. SessionStore queries: session_store_test.cpp; retention:
// retention_test.cpp; profiles: profile_store_test.cpp.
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

#include "storage/recorder.hpp"
#include "storage/recorder_test_util.hpp"
#include "storage/session_store.hpp"
#include "storage/storage_test_util.hpp"
#include "storage/telemetry_pack.hpp"

namespace g2u::storage {
namespace {

using test::info;
using test::query_int;
using test::query_text;
using test::record_session;
using test::Synthetic;
using test::TempDir;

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
