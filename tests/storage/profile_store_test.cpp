// ProfileStore: operator calibration profiles saved and loaded, and the one-time import of a
// profile file (the database copy wins afterwards).
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "storage/profile_store.hpp"
#include "storage/recorder.hpp"
#include "storage/storage_test_util.hpp"

namespace g2u::storage {
namespace {

using test::TempDir;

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

}  // namespace
}  // namespace g2u::storage
