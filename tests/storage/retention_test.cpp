// Retention (docs/storage.md "Retention"): a size limit removes the oldest finished sessions and
// never the running one; an age limit removes old sessions. Applied at start and after a session end.
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include "storage/recorder.hpp"
#include "storage/recorder_test_util.hpp"
#include "storage/session_store.hpp"

namespace g2u::storage {
namespace {

using test::info;
using test::query_int;
using test::query_text;
using test::record_session;
using test::Synthetic;
using test::TempDir;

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

}  // namespace
}  // namespace g2u::storage
