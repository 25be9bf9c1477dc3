// SessionStore on a recorded SQLite file: series (range, downsampling, absent fingers, aliases),
// CSV export, notes and delete.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>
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

}  // namespace
}  // namespace g2u::storage
