// Tests of scenario loading (the shipped files, line and field-path messages) and interpolation.
#include "glove/scenario.hpp"

#include <gtest/gtest.h>

#include <string>

namespace g2u::glove {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_scenario(text, "test.json");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, ShippedScenariosAllLoad) {
  const std::string dir = std::string(G2U_SOURCE_DIR) + "/data/scenarios";
  const auto all = list_scenarios(dir);
  for (const char* name : {"still", "calibration", "tilts", "grip", "altitude-steps", "flight"}) {
    bool found = false;
    for (const auto& s : all) {
      if (s.name != name) continue;
      found = true;
      EXPECT_TRUE(s.ok) << s.description;
      EXPECT_FALSE(s.description.empty()) << name;
    }
    EXPECT_TRUE(found) << name;
    const ScenarioSpec spec = load_scenario_file(resolve_scenario(name, dir));
    EXPECT_GT(spec.duration_s, 0.0) << name;
  }
  EXPECT_EQ(default_scenario_dir(), dir);
}

TEST(Scenario, SyntaxErrorsNameTheLine) {
  const std::string e = error_of("{\n  \"keyframes\": [\n    {\"t_s\": 0,}\n  ]\n}\n");
  EXPECT_NE(e.find("test.json:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("invalid JSON"), std::string::npos) << e;
  EXPECT_NE(error_of("").find("test.json:1:"), std::string::npos);
}

TEST(Scenario, SchemaErrorsNameTheFieldPath) {
  struct Case {
    std::string text, want;
  } cases[] = {
      {R"({"keyframes":[{"t_s":0},{"t_s":1,"pitch_deg":"up"}]})",
       "keyframes[1].pitch_deg: expected a number"},
      {R"({"keyframes":[{"t_s":0},{"t_s":1},{"t_s":2},{"t_s":3,"pitch_deg":95}]})",
       "keyframes[3].pitch_deg: value 95 outside"},
      {R"({"keyframes":[{"t_s":0},{"t_s":0}]})", "keyframes[1].t_s: must be greater"},
      {R"({"keyframes":[{"t_s":0,"fingers":{"pinky":3}}]})", "keyframes[0].fingers.pinky: unknown finger"},
      {R"({"keyframes":[{"t_s":0,"pos_m":[0,0]}]})", "keyframes[0].pos_m: expected an array of 3 numbers"},
      {R"({"keyframes":[{"roll_deg":0}]})", "keyframes[0].t_s: missing"},
      {R"({"keyframes":[]})", "keyframes: expected a non-empty array"},
      {R"({"description":"x"})", "keyframes: missing"},
      {R"({"keyframe":[]})", "keyframe: unknown field"},
      {R"({"sensor":{"noise":1},"keyframes":[{"t_s":0}]})", "sensor.noise: unknown field"},
      {R"({"tremor":{"amplitude_deg":-1},"keyframes":[{"t_s":0}]})",
       "tremor.amplitude_deg: value -1 outside"},
      {R"({"interpolation":"cubic","keyframes":[{"t_s":0}]})", "interpolation: expected"},
      {R"([1,2])", "document: expected an object"},
  };
  for (const Case& c : cases) {
    const std::string e = error_of(c.text);
    EXPECT_NE(e.find("test.json: " + c.want), std::string::npos) << c.text << "\n -> " << e;
  }
}

TEST(Scenario, UnknownNamesListTheKnownOnes) {
  const std::string dir = std::string(G2U_SOURCE_DIR) + "/data/scenarios";
  try {
    resolve_scenario("no-such-scenario", dir);
    FAIL();
  } catch (const ScenarioError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("unknown scenario 'no-such-scenario'"), std::string::npos);
    EXPECT_NE(m.find("tilts"), std::string::npos);
  }
  EXPECT_THROW(resolve_scenario("/nonexistent/x.json", dir), ScenarioError);
  EXPECT_THROW(load_scenario_file("/nonexistent/x.json"), ScenarioError);
}

TEST(Scenario, InterpolatesSmoothlyAndHoldsOmittedFields) {
  const ScenarioSpec spec = parse_scenario(
      R"({"keyframes":[{"t_s":0,"roll_deg":0,"pitch_deg":0,"yaw_deg":10,"fingers":{"all":0}},
                       {"t_s":2,"pitch_deg":40,"fingers":{"index":80},"button":true},
                       {"t_s":4}]})",
      "t.json");
  EXPECT_DOUBLE_EQ(spec.duration_s, 4.0);
  const Scenario s(spec, 1);
  struct Step {
    double t, pitch, yaw, index, thumb;
    bool button;
  } steps[] = {
      {-1, 0, 10, 0, 0, false},  {0, 0, 10, 0, 0, false},  {0.5, 40 * 0.15625, 10, 80 * 0.15625, 0, false},
      {1, 20, 10, 40, 0, false}, {2, 40, 10, 80, 0, true}, {3, 40, 10, 80, 0, true},
      {9, 40, 10, 80, 0, true}};
  for (const Step& st : steps) {
    const HandState h = s.at(st.t);
    const Euler e = to_euler(h.wrist_q);
    EXPECT_NEAR(e.pitch_rad * kRadToDeg, st.pitch, 1e-9) << st.t;
    EXPECT_NEAR(e.yaw_rad * kRadToDeg, st.yaw, 1e-9) << st.t;
    EXPECT_NEAR(h.flex_deg[1], st.index, 1e-9) << st.t;
    EXPECT_NEAR(h.flex_deg[0], st.thumb, 1e-9) << st.t;
    EXPECT_EQ(h.button, st.button) << st.t;
  }
  // Pitch positive = fingertips down: the fingertip axis points below the horizon.
  EXPECT_LT(rotate(s.at(2).wrist_q, {1, 0, 0}).z, -0.6);
}

TEST(Scenario, LoopsAndAddsBoundedTremor) {
  const ScenarioSpec spec = parse_scenario(
      R"({"loop":true,"duration_s":4,"tremor":{"amplitude_deg":0.5,"frequency_hz":9},
          "keyframes":[{"t_s":0,"roll_deg":0},{"t_s":2,"roll_deg":20}]})",
      "t.json");
  const Scenario s(spec, 3);
  EXPECT_EQ(s.duration_s(), 0.0);  // unbounded
  double max_dev = 0.0;
  for (int k = 0; k < 280; ++k) {
    const double t = 2.5 + k * 0.005;  // held at roll 20 (plus tremor) until the loop restarts at 4 s
    const Euler e = to_euler(s.at(t).wrist_q);
    max_dev = std::max(max_dev, std::fabs(e.roll_rad * kRadToDeg - 20.0));
  }
  EXPECT_GT(max_dev, 0.1);
  EXPECT_LT(max_dev, 0.51);
  EXPECT_NEAR(to_euler(s.at(5.0).wrist_q).roll_rad * kRadToDeg,
              to_euler(s.at(1.0).wrist_q).roll_rad * kRadToDeg, 1.0);
}

}  // namespace
}  // namespace g2u::glove
