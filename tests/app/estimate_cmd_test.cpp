// Tests of `g2u estimate` (the real binary) and of the IMU CSV reader behind it.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "app/imu_csv.hpp"

namespace g2u::app {
namespace {

namespace fs = std::filesystem;

struct RunResult {
  int code = -1;
  std::string out, err;
};

class EstimateCmd : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("g2u_estimate_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string file(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  static std::string slurp(const fs::path& p) {
    std::ifstream f(p);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  }
  RunResult run(const std::string& args) {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = std::string("'") + G2U_BINARY + "' estimate " + args + " >'" + out.string() +
                            "' 2>'" + err.string() + "'";
    const int st = std::system(cmd.c_str());
    return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(out), slurp(err)};
  }
  fs::path dir_;
};

const std::string kHeader = "t_s,gx,gy,gz,ax,ay,az,mx,my,mz\n";

std::string good_rows(int n) {
  std::string s = kHeader;
  for (int i = 0; i < n; ++i) {
    char line[160];
    std::snprintf(line, sizeof line, "%.4f,%.2f,0.5,-1.0,0.01,0.02,0.99,20.0,5.0,-40.0\n", i * 0.01,
                  10.0 * std::sin(i * 0.1));
    s += line;
  }
  return s;
}

TEST_F(EstimateCmd, HelpDocumentsEveryOption) {
  const RunResult r = run("--help");
  EXPECT_EQ(r.code, 0);
  for (const char* opt : {"--input", "--rate", "--filter", "madgwick", "robust", "--no-mag", "--beta", "ENU",
                          "t_s,qw,qx,qy,qz", "t_s,gx,gy,gz,ax,ay,az,mx,my,mz"})
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
}

TEST_F(EstimateCmd, WritesOneFiniteUnitRowPerInputRow) {
  const std::string in = file("in.csv", good_rows(500));
  struct Case {
    const char* args;
  };
  const Case cases[] = {
      {""}, {"--filter robust --no-mag"}, {"--filter madgwick"}, {"--filter=madgwick --no-mag --beta=0.12"}};
  for (const auto& c : cases) {
    const RunResult r = run("--input '" + in + "' --rate 100 " + c.args);
    ASSERT_EQ(r.code, 0) << c.args << r.err;
    const auto parsed = r.out;
    std::istringstream lines(parsed);
    std::string line;
    std::getline(lines, line);
    EXPECT_EQ(line, "t_s,qw,qx,qy,qz");
    int n = 0;
    while (std::getline(lines, line)) {
      double t, w, x, y, z;
      ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf", &t, &w, &x, &y, &z), 5) << line;
      EXPECT_NEAR(t, n * 0.01, 1e-9);
      EXPECT_NEAR(w * w + x * x + y * y + z * z, 1.0, 1e-8);
      ++n;
    }
    EXPECT_EQ(n, 500) << c.args;
  }
}

TEST_F(EstimateCmd, BadOptionsAreUsageErrors) {
  const std::string in = file("in.csv", good_rows(5));
  const std::string i = "--input '" + in + "' ";
  struct Case {
    std::string args;
    const char* says;
  };
  const Case cases[] = {{"--rate 100", "--input"},
                        {i, "--rate"},
                        {i + "--rate 0", "--rate"},
                        {i + "--rate -5", "--rate"},
                        {i + "--rate abc", "--rate"},
                        {i + "--rate 100 --filter vqf", "--filter"},
                        {i + "--rate 100 --filter madgwick --beta -1", "--beta"},
                        {i + "--rate 100 --beta 0.1", "--beta"},
                        {i + "--rate 100 --frobnicate", "unknown option"},
                        {i + "--rate", "--rate"}};
  for (const auto& c : cases) {
    const RunResult r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << " -> " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args;
  }
}

TEST_F(EstimateCmd, BadFilesNameTheLine) {
  struct Case {
    const char* name;
    std::string text;
    const char* says;
  };
  const Case cases[] = {
      {"header.csv", "time,gx,gy,gz,ax,ay,az,mx,my,mz\n0,0,0,0,0,0,1,0,0,0\n", ":1: bad header"},
      {"empty.csv", "", "empty file"},
      {"columns.csv", kHeader + "0,0,0,0,0,0,1,1,2,3\n0.01,0,0,0,0,0,1,1,2\n", ":3: expected 10 columns"},
      {"more.csv", kHeader + "0,0,0,0,0,0,1,1,2,3,4\n", ":2: expected 10 columns, found more"},
      {"text.csv", kHeader + "0,0,0,0,0,0,1,1,2,3\n0.01,0,0,0,0,0,1,1,2,3\n0.02,0,x1,0,0,0,1,1,2,3\n",
       ":4: column 3: not a number"},
      {"partial_mag.csv", kHeader + "0,0,0,0,0,0,1,1,,3\n", ":2: mx,my,mz"},
      {"empty_gyro.csv", kHeader + "0,,0,0,0,0,1,1,2,3\n", ":2: column 2 is empty"},
  };
  for (const auto& c : cases) {
    const RunResult r = run("--input '" + file(c.name, c.text) + "' --rate 100");
    EXPECT_EQ(r.code, 1) << c.name;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.name << " -> " << r.err;
  }
  const RunResult missing = run("--input '" + (dir_ / "nope.csv").string() + "' --rate 100");
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("cannot read"), std::string::npos);
}

TEST_F(EstimateCmd, NaNRowsAndGapsAreScreenedNotFatal) {
  std::string text = kHeader;
  text += "0,0,0,0,0,0,1,,,\n";                // no magnetometer on this row
  text += "0.01,nan,0,0,0,0,1,20,0,-40\n";     // skipped and counted
  text += "0.02,0,0,0,0,0,1,20,0,-40\r\n";     // CRLF is fine
  text += "5.00,0,0,0,0,0,1,20,0,-40\n";       // clock jump: no integration
  text += "5.01,+1.5,0,0,0,0,1,20,0,-40\n\n";  // explicit sign, trailing blank line
  const RunResult r = run("--input '" + file("nan.csv", text) + "' --rate 100");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 6);
  EXPECT_EQ(r.out.find("nan"), std::string::npos);
  EXPECT_NE(r.err.find("1 non-finite"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1 bad time step"), std::string::npos) << r.err;
}

TEST(ImuCsv, ParsesFieldsAndMagPresence) {
  const auto r = parse_imu_csv(kHeader + "0.5,1,2,3,0.1,0.2,0.9,10,20,30\n0.6,1,2,3,0.1,0.2,0.9,,,\n");
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_EQ(r.rows[0].t_s, 0.5);
  EXPECT_EQ(r.rows[0].sample.gyr_deg_s, (Vec3{1, 2, 3}));
  EXPECT_EQ(r.rows[0].sample.acc_g, (Vec3{0.1, 0.2, 0.9}));
  EXPECT_EQ(r.rows[0].sample.mag_uT, (Vec3{10, 20, 30}));
  EXPECT_TRUE(r.rows[0].sample.has_mag);
  EXPECT_FALSE(r.rows[1].sample.has_mag);
  const auto t = parse_truth_csv("t_s,qw,qx,qy,qz,movement\n0,nan,nan,nan,nan,0\n0.1,1,0,0,0,1\n");
  ASSERT_TRUE(t.ok()) << t.error;
  EXPECT_FALSE(is_finite(t.rows[0].q));
  EXPECT_TRUE(t.rows[1].movement);
}

}  // namespace
}  // namespace g2u::app
