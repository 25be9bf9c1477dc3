// Tests of the world: loader errors, shipped worlds, geometry, and collisions/gates/grasping in flight.
#include "uav/sim/world.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/sim_helpers.hpp"
#include "uav/sim/multicopter.hpp"

namespace g2u::sim {
namespace {

using testing::fly_to_hover;
using testing::of_kind;
using testing::open_world;
using testing::run;

TEST(WorldLoader, ShippedWorldsLoad) {
  for (const char* name : {"empty", "warehouse"}) {
    const WorldLoad r = load_world_file(std::string(G2U_SOURCE_DIR) + "/data/worlds/" + name + ".json");
    ASSERT_TRUE(r.world) << r.error;
    EXPECT_EQ(r.world->name, name);
  }
  const WorldLoad w = load_world_file(std::string(G2U_SOURCE_DIR) + "/data/worlds/warehouse.json");
  ASSERT_TRUE(w.world);
  EXPECT_EQ(w.world->gates.size(), 1u);
  EXPECT_EQ(w.world->objects.size(), 2u);
  EXPECT_GE(w.world->boxes.size(), 4u);
  // parcel_blue sits on the pallet (top 0.15 m) with its grasp point 0.25 m above it.
  EXPECT_NEAR(-w.world->objects[1].pos_ned_m.z, 0.40, 1e-12);
  EXPECT_NEAR(-w.world->objects[0].pos_ned_m.z, 0.20, 1e-12);
}

TEST(WorldLoader, ConvertsAltitudesToNed) {
  const WorldLoad r =
      parse_world(R"({"obstacles":[{"type":"box","north_m":[1,2],"east_m":[3,4],"alt_m":[0.5,3]}]})");
  ASSERT_TRUE(r.world) << r.error;
  const BoxObstacle& b = r.world->boxes.at(0);
  EXPECT_EQ(b.name, "box0");
  EXPECT_EQ(b.min_ned_m, (Vec3{1, 3, -3}));
  EXPECT_EQ(b.max_ned_m, (Vec3{2, 4, -0.5}));
}

struct ErrorCase {
  const char* json;
  const char* expected;  // substring of the error
};

TEST(WorldLoader, ErrorsNameTheFieldAndTheFault) {
  const ErrorCase cases[] = {
      {R"({"nmae":"x"})", "w: nmae: unknown field"},
      {R"({"bounds":{"north_m":[5,1],"east_m":[0,1]}})", "bounds.north_m: expected low < high"},
      {R"({"bounds":{"north_m":[0,1]}})", "bounds.east_m: missing"},
      {R"({"obstacles":[{"type":"box","north_m":[0,1],"east_m":[0,1],"alt_m":"high"}]})",
       "obstacles[0].alt_m: expected [low, high]"},
      {R"({"obstacles":[{},{"type":"box"}]})", "obstacles[0].type: missing"},
      {R"({"obstacles":[{"type":"cone"}]})", "obstacles[0].type: expected \"box\" or \"cylinder\""},
      {R"({"obstacles":[{"type":"cylinder","north_m":0,"east_m":0,"radius_m":-1,"alt_m":[0,1]}]})",
       "obstacles[0].radius_m: must be > 0"},
      {R"({"obstacles":[{"type":"cylinder","north_m":"a","east_m":0,"radius_m":1,"alt_m":[0,1]}]})",
       "obstacles[0].north_m: expected a number, got string"},
      {R"({"gates":[{"north_m":1,"east_m":0}]})", "gates[0].alt_m: missing"},
      {R"({"objects":[{"north_m":1,"east_m":0,"mass_kg":0}]})", "objects[0].mass_kg: must be > 0"},
      {R"({"objects":{}})", "objects: expected an array"},
      {R"({"wind":{"seed":-3}})", "wind.seed: expected a non-negative integer"},
      {R"({"start":{"north_m":500}})", "start: lies outside bounds"},
      {R"({"version":2})", "version: unsupported"},
      {R"({"gates":[{"name":"a","north_m":1,"east_m":0,"alt_m":1},{"name":"a","north_m":2,"east_m":0,"alt_m":1}]})",
       "duplicate name \"a\""},
      {"{\n  \"name\": \"x\",\n  \"bounds\": {\n    \"north_m\": [0, 1],, \n  }\n}", "w:4:23: invalid JSON"},
      {"[1, 2]", "w: expected an object, got array"},
      {R"({"obstacles":[{"type":"cylinder","name":"post","north_m":0.2,"east_m":0,"radius_m":0.5,"alt_m":[0,2]}]})",
       "start: lies inside obstacle \"post\""},
  };
  for (const ErrorCase& c : cases) {
    const WorldLoad r = parse_world(c.json, "w");
    EXPECT_FALSE(r.world) << c.json;
    EXPECT_NE(r.error.find(c.expected), std::string::npos) << "got: " << r.error;
  }
}

TEST(WorldLoader, MissingFileIsAnError) {
  const WorldLoad r = load_world_file("/nonexistent/w.json");
  EXPECT_FALSE(r.world);
  EXPECT_NE(r.error.find("cannot open"), std::string::npos);
}

struct ContactCase {
  Vec3 c;
  bool touching;
  Vec3 normal;
};

TEST(WorldGeometry, SphereAgainstBox) {
  const BoxObstacle b{"b", {0, 0, -2}, {1, 1, 0}};
  const ContactCase cases[] = {
      {{-0.2, 0.5, -1}, true, {-1, 0, 0}},
      {{-0.31, 0.5, -1}, false, {}},
      {{0.5, 0.5, -2.1}, true, {0, 0, -1}},
      {{0.9, 0.5, -1}, true, {1, 0, 0}},  // inside: nearest face
      {{1.2, 1.2, -1}, true, {std::sqrt(0.5), std::sqrt(0.5), 0}},
  };
  for (const ContactCase& k : cases) {
    const auto c = sphere_contact(b, k.c, 0.3);
    ASSERT_EQ(c.has_value(), k.touching) << k.c.x << "," << k.c.y << "," << k.c.z;
    if (!c) continue;
    EXPECT_NEAR(c->normal.x, k.normal.x, 1e-9);
    EXPECT_NEAR(c->normal.y, k.normal.y, 1e-9);
    EXPECT_NEAR(c->normal.z, k.normal.z, 1e-9);
    EXPECT_GT(c->penetration_m, 0.0);
  }
}

TEST(WorldGeometry, SphereAgainstCylinder) {
  const CylinderObstacle cyl{"c", 0, 0, 0.5, 0, 3};
  EXPECT_TRUE(sphere_contact(cyl, {0.7, 0, -1}, 0.3));
  EXPECT_FALSE(sphere_contact(cyl, {0.81, 0, -1}, 0.3));
  EXPECT_FALSE(sphere_contact(cyl, {0, 0, -3.31}, 0.3));
  const auto top = sphere_contact(cyl, {0, 0, -3.2}, 0.3);
  ASSERT_TRUE(top);
  EXPECT_NEAR(top->normal.z, -1.0, 1e-12);
  EXPECT_NEAR(top->penetration_m, 0.1, 1e-12);
}

TEST(WorldGeometry, GateCrossing) {
  const Gate g{"g", {10, 0, -1.5}, 90.0, 2.0, 2.0};  // passage eastwards
  EXPECT_EQ(gate_crossing(g, {10, -0.1, -1.5}, {10, 0.1, -1.5}), 1);
  EXPECT_EQ(gate_crossing(g, {10, 0.1, -1.5}, {10, -0.1, -1.5}), -1);
  EXPECT_EQ(gate_crossing(g, {11.1, -0.1, -1.5}, {11.1, 0.1, -1.5}), 0);  // beside the frame
  EXPECT_EQ(gate_crossing(g, {10, -0.1, -2.6}, {10, 0.1, -2.6}), 0);      // above it
  EXPECT_EQ(gate_crossing(g, {10, 0.1, -1.5}, {10, 0.2, -1.5}), 0);       // no crossing
}

World world_with_box() {
  World w = open_world();
  w.boxes.push_back({"crate", {5, -2, -3}, {6, 2, 0}});
  return w;
}

TEST(WorldInFlight, CollisionWithABoxIsReportedOncePerContact) {
  Multicopter m({}, world_with_box());
  fly_to_hover(m);
  ASSERT_EQ(m.set_velocity({2, 0, 0, 0}), Result::accepted);
  double max_x = -1e9;
  for (int i = 0; i < 400; ++i) {  // 8 s: arrives and keeps pushing
    m.step(0.02);
    max_x = std::max(max_x, m.telemetry().pos_ned_m.x);
  }
  auto hits = of_kind(m.take_events(), EventKind::collision);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_EQ(hits[0].name, "crate");
  EXPECT_NEAR(hits[0].speed_m_s, 2.0, 0.05);
  EXPECT_LE(max_x, 5.0 - 0.3 + 1e-9);  // never inside the box
  m.set_velocity({-1, 0, 0, 0});
  run(m, 2.0);
  m.set_velocity({1, 0, 0, 0});
  run(m, 5.0);
  hits = of_kind(m.take_events(), EventKind::collision);
  ASSERT_EQ(hits.size(), 1u);  // a new contact, a new event
  EXPECT_NEAR(hits[0].speed_m_s, 1.0, 0.05);
}

TEST(WorldInFlight, GeofenceStopsTheVehicle) {
  World w = open_world();
  w.bounds_min_ned_m = {-5, -5, -10};
  w.bounds_max_ned_m = {5, 5, 0};
  Multicopter m({}, w);
  fly_to_hover(m);
  m.set_velocity({0, 3, 0, 0});
  run(m, 6.0);
  EXPECT_LE(m.telemetry().pos_ned_m.y, 5.0);
  const auto hits = of_kind(m.take_events(), EventKind::collision);
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_EQ(hits[0].name, "bounds");
}

TEST(WorldInFlight, GatePassageIsDetected) {
  World w = open_world();
  w.gates.push_back({"g1", {8, 0, -2}, 0.0, 2.0, 2.0});
  struct Case {
    double east_m;
    std::size_t passes;
  };
  for (const Case& c : {Case{0.0, 1}, Case{0.9, 1}, Case{1.2, 0}}) {
    w.start.pos_ned_m = {0, c.east_m, 0};
    Multicopter m({}, w);
    fly_to_hover(m);
    m.set_velocity({3, 0, 0, 0});
    run(m, 5.0);
    const auto passes = of_kind(m.take_events(), EventKind::gate_passed);
    ASSERT_EQ(passes.size(), c.passes) << c.east_m;
    if (c.passes) {
      EXPECT_EQ(passes[0].direction, 1);
    }
  }
}

struct GraspCase {
  double offset_north_m;  // object position relative to the gripper point
  double offset_down_m;
  bool grasped;
};

TEST(WorldInFlight, GraspOnlyWithinReach) {
  // Gripper point = position + 0.15 m down; grasp radius 0.3 m.
  const GraspCase cases[] = {{0.0, 0.0, true},   {0.29, 0.0, true},   {0.0, 0.29, true},
                             {0.31, 0.0, false}, {0.25, 0.25, false}, {2.0, 0.0, false}};
  for (const GraspCase& c : cases) {
    World w = open_world();
    const double alt = 1.0;
    w.objects.push_back({"parcel", {c.offset_north_m, 0, -(alt - 0.15 - c.offset_down_m)}, 0.4, 0.3, 0.2});
    Multicopter m({}, w);
    fly_to_hover(m, alt);
    // Snap exactly onto the hover point so the reach is tested at the stated distances.
    MulticopterState s = m.state();
    s.pos_ned_m = {0, 0, -alt};
    s.vel_ned_m_s = {};
    m.set_state(s);
    ASSERT_EQ(m.gripper(GripperAction::close), Result::accepted);
    const auto ev = m.take_events();
    EXPECT_EQ(of_kind(ev, EventKind::object_grasped).size(), c.grasped ? 1u : 0u) << c.offset_north_m;
    EXPECT_EQ(of_kind(ev, EventKind::grasp_missed).size(), c.grasped ? 0u : 1u);
    EXPECT_EQ(m.state().held_object, c.grasped ? 0 : -1);
    EXPECT_TRUE(m.telemetry().gripper_closed);
  }
}

TEST(WorldInFlight, CarriedObjectFollowsAndDropsOntoTheSurfaceBelow) {
  World w = open_world();
  w.boxes.push_back({"table", {4, -1, -1}, {6, 1, 0}});  // 1 m high
  w.objects.push_back({"parcel", {0, 0, -0.2}, 0.4, 0.3, 0.2});
  w.objects.push_back({"anvil", {0.1, 0, -0.2}, 5.0, 0.3, 0.2});
  Multicopter m({}, w);
  // On the ground the gripper point is 0.15 m below the position: the parcel is 0.35 m away.
  m.gripper(GripperAction::close);
  EXPECT_EQ(m.state().held_object, -1);
  m.gripper(GripperAction::open);
  fly_to_hover(m, 1.0);
  {
    MulticopterState s = m.state();
    s.pos_ned_m = {0, 0, -0.35};
    m.set_state(s);
  }
  m.gripper(GripperAction::close);
  ASSERT_EQ(m.state().held_object, 0);  // the anvil is within reach too, but too heavy
  m.take_events();
  m.set_velocity({0, 0, -1, 0});
  run(m, 2.0);
  m.set_velocity({2, 0, 0, 0});
  run(m, 2.7);
  m.hold();
  run(m, 3.0);
  const Vec3 held = m.state().objects[0].pos_ned_m;
  EXPECT_NEAR(held.x, m.telemetry().pos_ned_m.x, 1e-9);
  ASSERT_GT(m.telemetry().pos_ned_m.x, 4.2);
  ASSERT_LT(m.telemetry().pos_ned_m.x, 5.8);
  m.gripper(GripperAction::open);
  EXPECT_NEAR(-m.state().objects[0].pos_ned_m.z, 1.0 + 0.2, 1e-12);  // on the table top
  EXPECT_EQ(of_kind(m.take_events(), EventKind::object_released).size(), 1u);
  EXPECT_GT(m.current_a(), 0.0);
}

TEST(WorldInFlight, HardImpactDropsThePayload) {
  World w = world_with_box();
  w.objects.push_back({"parcel", {0, 0, -0.2}, 0.4, 0.3, 0.2});
  Multicopter m({}, w);
  fly_to_hover(m, 1.0);
  MulticopterState s = m.state();
  s.pos_ned_m = {0, 0, -0.35};
  m.set_state(s);
  m.gripper(GripperAction::close);
  ASSERT_EQ(m.state().held_object, 0);
  m.set_velocity({0, 0, -1, 0});
  run(m, 1.5);
  m.set_velocity({4, 0, 0, 0});
  run(m, 3.0);
  const auto ev = m.take_events();
  EXPECT_EQ(of_kind(ev, EventKind::object_dropped).size(), 1u);
  EXPECT_EQ(m.state().held_object, -1);
  EXPECT_NEAR(m.state().objects[0].pos_ned_m.z, -0.2, 1e-12);  // fell to the ground
}

TEST(WorldInFlight, WarehouseGateRunAndPickup) {
  const WorldLoad load = load_world_file(std::string(G2U_SOURCE_DIR) + "/data/worlds/warehouse.json");
  ASSERT_TRUE(load.world) << load.error;
  Multicopter m({}, *load.world);
  fly_to_hover(m, 1.3);
  m.set_velocity({3, 0, 0, 0});  // straight up the aisle, through gate_1
  run(m, 4.5);
  m.hold();
  run(m, 4.0);
  auto ev = m.take_events();
  const auto passes = of_kind(ev, EventKind::gate_passed);
  ASSERT_EQ(passes.size(), 1u);
  EXPECT_EQ(passes[0].name, "gate_1");
  EXPECT_EQ(passes[0].direction, 1);
  EXPECT_TRUE(of_kind(ev, EventKind::collision).empty());
  // Back to parcel_red (north 3, east 2, grasp point at 0.2 m): hover 0.15 m above it and grab.
  MulticopterState s = m.state();
  s.pos_ned_m = {3.0, 2.0, -0.35 - 0.15};
  s.vel_ned_m_s = {};
  m.set_state(s);
  m.hold();
  run(m, 3.0);
  ASSERT_EQ(m.gripper(GripperAction::close), Result::accepted);
  ev = m.take_events();
  ASSERT_EQ(of_kind(ev, EventKind::object_grasped).size(), 1u);
  EXPECT_EQ(of_kind(ev, EventKind::object_grasped)[0].name, "parcel_red");
}

}  // namespace
}  // namespace g2u::sim
