// Session begin/end rules against a real recorder on a temporary SQLite file.
#include "app/session_lifecycle.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "storage/recorder.hpp"
#include "storage/session_store.hpp"
#include "storage/storage_test_util.hpp"

namespace g2u::app {
namespace {

constexpr TimeUs kS = 1'000'000;
constexpr TimeUs kSilence = 60 * kS;

struct Fixture {
  storage::test::TempDir dir;
  std::string db = dir.file("sessions.db");
  std::vector<nlohmann::json> events;
  int described = 0;
  SessionLifecycle sessions{[this](TimeUs now) {
                              ++described;
                              storage::SessionInfo i;
                              i.glove_id = "g1";
                              i.start_us = now;
                              return i;
                            },
                            [this](nlohmann::json e, TimeUs) { events.push_back(std::move(e)); }};
};

TEST(SessionLifecycle, WithoutARecorderNothingOpensAndStartIsRefused) {
  Fixture f;
  f.sessions.on_glove_frame(1 * kS);
  EXPECT_FALSE(f.sessions.open());
  const uav::ActionResult r = f.sessions.start(2 * kS);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.code, "not_recording");
  f.sessions.stop(3 * kS, "stop");
  EXPECT_TRUE(f.events.empty());
  EXPECT_EQ(f.described, 0);
}

TEST(SessionLifecycle, GloveOpensSilenceEndsButNotWhileFlying) {
  Fixture f;
  storage::Recorder rec(f.db);
  f.sessions.attach(&rec);
  f.sessions.on_glove_frame(1 * kS);
  ASSERT_TRUE(f.sessions.open());
  const std::int64_t first = *f.sessions.id();
  ASSERT_EQ(f.events.size(), 1u);
  EXPECT_EQ(f.events[0]["action"], "started");
  EXPECT_EQ(f.events[0]["session_id"], first);
  f.sessions.on_glove_frame(2 * kS);
  EXPECT_EQ(f.described, 1) << "one session per stream";

  // Silent longer than end_silence while flying: the session goes on.
  f.sessions.on_tick(2 * kS + kSilence + 1, 2 * kS, kSilence, /*vehicle_flying=*/true);
  EXPECT_TRUE(f.sessions.open());
  f.sessions.on_tick(2 * kS + kSilence, 2 * kS, kSilence, false);
  EXPECT_TRUE(f.sessions.open()) << "exactly end_silence is not longer";
  f.sessions.on_tick(2 * kS + kSilence + 1, 2 * kS, kSilence, false);
  EXPECT_FALSE(f.sessions.open());
  ASSERT_EQ(f.events.size(), 2u);
  EXPECT_EQ(f.events[1]["action"], "stopped");
  EXPECT_EQ(f.events[1]["reason"], "glove_silence");

  // The glove back: a new session.
  f.sessions.on_glove_frame(100 * kS);
  ASSERT_TRUE(f.sessions.open());
  EXPECT_GT(*f.sessions.id(), first);
  rec.flush();
  const auto row = storage::SessionStore(f.db).get(first);
  ASSERT_TRUE(row);
  EXPECT_EQ((*row)["end_reason"], "glove_silence");
}

TEST(SessionLifecycle, OperatorStopPausesTheAutomaticStartUntilTheGlovePauses) {
  Fixture f;
  storage::Recorder rec(f.db);
  f.sessions.attach(&rec);
  f.sessions.on_glove_frame(1 * kS);
  f.sessions.stop(2 * kS, "stop");
  EXPECT_FALSE(f.sessions.open());
  f.sessions.on_glove_frame(3 * kS);
  EXPECT_FALSE(f.sessions.open()) << "after the operator's stop the stream does not reopen";
  // The glove pauses (a long silence on the ground): its next frame opens a session again.
  f.sessions.on_tick(3 * kS + kSilence + 1, 3 * kS, kSilence, false);
  f.sessions.on_glove_frame(3 * kS + kSilence + 2);
  EXPECT_TRUE(f.sessions.open());
}

TEST(SessionLifecycle, StartIsRefusedWhileOpenAndResumesAfterStop) {
  Fixture f;
  storage::Recorder rec(f.db);
  f.sessions.attach(&rec);
  EXPECT_TRUE(f.sessions.start(1 * kS).ok) << "a session before the glove streams";
  const uav::ActionResult again = f.sessions.start(2 * kS);
  EXPECT_FALSE(again.ok);
  EXPECT_EQ(again.code, "session_running");
  f.sessions.stop(3 * kS, "stop");
  f.sessions.on_glove_frame(4 * kS);
  EXPECT_FALSE(f.sessions.open());
  EXPECT_TRUE(f.sessions.start(5 * kS).ok) << "the operator's start clears the pause";
  f.sessions.stop(6 * kS, "glove_silence");
  f.sessions.on_glove_frame(7 * kS);
  EXPECT_TRUE(f.sessions.open()) << "only the operator's stop pauses";
}

}  // namespace
}  // namespace g2u::app
