// Operator profiles: in a data folder without a database, in the database with a one-time import.
#include "app/profile_io.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "storage/storage_test_util.hpp"

namespace g2u::app {
namespace {

TEST(ProfileIo, FilesWithoutADatabase) {
  storage::test::TempDir dir;
  ProfileIo io("", dir.path());
  EXPECT_FALSE(io.load("ana"));
  const std::string where = io.save("ana", {{"neutral", {{"present", true}}}});
  EXPECT_EQ(where, dir.file("profile-ana.json"));
  const auto back = io.load("ana");
  ASSERT_TRUE(back);
  EXPECT_EQ((*back)["neutral"]["present"], true);
  EXPECT_FALSE(io.load("ben")) << "profiles are per operator";
}

TEST(ProfileIo, AFileThatIsNotJsonIsAnError) {
  storage::test::TempDir dir;
  std::ofstream(dir.file("profile-ana.json")) << "{not json";
  ProfileIo io("", dir.path());
  try {
    io.load("ana");
    FAIL() << "a broken profile must not load as none";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("profile-ana.json is not valid JSON"), std::string::npos)
        << e.what();
  }
}

TEST(ProfileIo, DatabaseImportsAnOldFileOnceAndSavesThere) {
  storage::test::TempDir dir;
  std::ofstream(dir.file("profile-ana.json")) << R"({"fingers": [1, 2]})";
  const std::string db = dir.file("g2u.db");
  {
    ProfileIo io(db, dir.path());
    const auto imported = io.load("ana");
    ASSERT_TRUE(imported);
    EXPECT_EQ((*imported)["fingers"][1], 2);
    const std::string where = io.save("ana", {{"fingers", {3}}});
    EXPECT_EQ(where, "database " + db + ", operator 'ana'");
  }
  // The file is left as it was; the database's newer profile wins from now on.
  ProfileIo again(db, dir.path());
  const auto back = again.load("ana");
  ASSERT_TRUE(back);
  EXPECT_EQ((*back)["fingers"][0], 3);
}

}  // namespace
}  // namespace g2u::app
