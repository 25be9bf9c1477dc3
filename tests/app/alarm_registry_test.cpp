// The alarm registry: which raise and clear calls produce an event, and what the snapshot lists.
#include "app/alarm_registry.hpp"

#include <gtest/gtest.h>

namespace g2u::app {
namespace {

TEST(AlarmRegistry, RaiseOnceThenOnlyWhenTheMessageChanges) {
  AlarmRegistry r;
  const auto first = r.raise("glove_stale", "no fresh glove frame", 100);
  ASSERT_TRUE(first);
  EXPECT_EQ((*first)["code"], "glove_stale");
  EXPECT_EQ((*first)["active"], true);
  EXPECT_EQ((*first)["message"], "no fresh glove frame");
  EXPECT_FALSE(r.raise("glove_stale", "no fresh glove frame", 200)) << "same message: no new event";
  const auto changed = r.raise("glove_stale", "still no frame", 300);
  ASSERT_TRUE(changed);
  EXPECT_EQ((*changed)["message"], "still no frame");
  ASSERT_EQ(r.list().size(), 1u);
  EXPECT_EQ(r.list()[0].since_ms, 100) << "since_ms is the first raise's";
  EXPECT_EQ(r.list()[0].message, "still no frame");
}

TEST(AlarmRegistry, ClearGivesAnEventOnlyForAnActiveAlarm) {
  AlarmRegistry r;
  EXPECT_FALSE(r.clear("uav_link_lost"));
  r.raise("uav_link_lost", "no telemetry", 5);
  EXPECT_TRUE(r.active("uav_link_lost"));
  const auto cleared = r.clear("uav_link_lost");
  ASSERT_TRUE(cleared);
  EXPECT_EQ((*cleared)["active"], false);
  EXPECT_EQ((*cleared)["message"], "");
  EXPECT_FALSE(r.active("uav_link_lost"));
  EXPECT_FALSE(r.clear("uav_link_lost"));
  // Raised again after a clear: a new since_ms.
  r.raise("uav_link_lost", "no telemetry", 900);
  EXPECT_EQ(r.list()[0].since_ms, 900);
}

TEST(AlarmRegistry, ListIsOrderedByCode) {
  AlarmRegistry r;
  r.raise("recorder", "queue full", 1);
  r.raise("glove_lost", "silent", 2);
  r.raise("takeoff_failed", "refused", 3);
  const auto l = r.list();
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[0].code, "glove_lost");
  EXPECT_EQ(l[1].code, "recorder");
  EXPECT_EQ(l[2].code, "takeoff_failed");
}

}  // namespace
}  // namespace g2u::app
