#include "hw/sim/world_loader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <unistd.h>

namespace autochair::hw::sim {
namespace {

using ::testing::HasSubstr;
using ::testing::MatchesRegex;
using ::testing::StartsWith;

constexpr char kSource[] = "worlds/x.json";

// A world with the required keys and `rest` (more members, each with a leading comma).
std::string WorldJson(const std::string& rest) {
  return R"({"format": "autochair-world/1", "name": "t")" + rest + "}";
}

// The message ParseWorld gives for `text`; fails the test if it parsed or used another code.
std::string ErrorOf(const std::string& text) {
  auto world = ParseWorld(text, kSource);
  EXPECT_FALSE(world.ok()) << "parsed: " << text;
  if (world.ok()) return "";
  EXPECT_EQ(world.status().code(), "invalid_world");
  return world.status().message();
}

// The example of ../shared/specs/world-format.md, verbatim.
constexpr char kSpecExample[] = R"({
  "format": "autochair-world/1",
  "name": "door-a-hinged",
  "description": "free text",
  "defaults": {"wall_height": 2.4, "wall_thickness": 0.12, "material": "paint"},
  "walls":     [{"from": [0, 0], "to": [5, 0], "thickness": 0.12, "height": 2.4, "material": "paint"}],
  "boxes":     [{"center": [2, 3], "size": [0.8, 0.4], "z": [0, 1.8], "yaw": 0.0, "material": "wood", "name": "bookshelf"}],
  "cylinders": [{"center": [1, 1], "radius": 0.02, "z": [0, 0.7], "material": "metal", "name": "table leg"}],
  "doors":     [{"name": "A", "left": [3.0, 0.0], "right": [3.89, 0.0], "header_height": 2.03,
                 "leaf": {"hinge": "left", "open_deg": 90, "side": "+", "thickness": 0.04, "material": "wood"},
                 "jambs": {"depth": 0.14, "width": 0.04}}],
  "floor":     {"material": "paint", "holes": [{"polygon": [[6, 0], [7, 0], [7, 1], [6, 1]], "depth": 0.18}]},
  "people":    [{"name": "visitor", "radius": 0.25, "height": 1.75, "path": [[0, 2], [8, 2]], "speed": 1.0,
                 "loop": true, "start_s": 2.0, "wait_s": 0.0}],
  "starts":    [{"name": "s1", "pose": [1.0, 1.0, 0.0]}],
  "goals":     [{"name": "kitchen", "pose": [7.0, 4.0, 1.57]}],
  "door_trials": [{"door": "A", "start": [3.4, 1.8, -1.57]}]
})";

TEST(ParseWorldTest, TheSpecExampleLoadsWithEveryField) {
  auto w = ParseWorld(kSpecExample, kSource);
  ASSERT_TRUE(w.ok()) << w.status().ToString();
  EXPECT_EQ(w->name, "door-a-hinged");
  EXPECT_EQ(w->description, "free text");
  ASSERT_EQ(w->walls.size(), 1u);
  EXPECT_EQ(w->walls[0].to, Eigen::Vector2d(5, 0));
  EXPECT_DOUBLE_EQ(w->walls[0].height, 2.4);
  ASSERT_EQ(w->boxes.size(), 1u);
  EXPECT_EQ(w->boxes[0].name, "bookshelf");
  EXPECT_EQ(w->boxes[0].size, Eigen::Vector2d(0.8, 0.4));
  EXPECT_DOUBLE_EQ(w->boxes[0].z_top, 1.8);
  EXPECT_EQ(w->boxes[0].material, Material::kWood);
  ASSERT_EQ(w->cylinders.size(), 1u);
  EXPECT_DOUBLE_EQ(w->cylinders[0].radius, 0.02);
  EXPECT_EQ(w->cylinders[0].material, Material::kMetal);
  ASSERT_EQ(w->doors.size(), 1u);
  const Door& door = w->doors[0];
  EXPECT_NEAR(door.width(), 0.89, 1e-12);
  ASSERT_TRUE(door.leaf.has_value());
  EXPECT_EQ(door.leaf->hinge, DoorLeaf::Hinge::kLeft);
  EXPECT_EQ(door.leaf->side, +1);
  EXPECT_DOUBLE_EQ(door.leaf->open_deg, 90);
  ASSERT_TRUE(door.jambs.has_value());
  EXPECT_DOUBLE_EQ(door.jambs->depth, 0.14);
  ASSERT_EQ(w->floor.holes.size(), 1u);
  EXPECT_EQ(w->floor.holes[0].polygon.size(), 4u);
  EXPECT_DOUBLE_EQ(w->floor.holes[0].depth, 0.18);
  ASSERT_EQ(w->people.size(), 1u);
  EXPECT_TRUE(w->people[0].loop);
  EXPECT_DOUBLE_EQ(w->people[0].start_s, 2.0);
  EXPECT_EQ(w->people[0].path.back(), Eigen::Vector2d(8, 2));
  ASSERT_EQ(w->starts.size(), 1u);
  EXPECT_EQ(w->starts[0].name, "s1");
  ASSERT_EQ(w->goals.size(), 1u);
  EXPECT_DOUBLE_EQ(w->goals[0].pose.yaw(), 1.57);
  ASSERT_EQ(w->door_trials.size(), 1u);
  EXPECT_EQ(w->door_trials[0].door, "A");
  EXPECT_DOUBLE_EQ(w->door_trials[0].start.y(), 1.8);
}

TEST(ParseWorldTest, OnlyFormatAndNameAreRequired) {
  auto w = ParseWorld(WorldJson(""), kSource);
  ASSERT_TRUE(w.ok()) << w.status().ToString();
  EXPECT_EQ(w->name, "t");
  EXPECT_TRUE(w->walls.empty());
  EXPECT_TRUE(w->doors.empty());
  EXPECT_TRUE(w->floor.holes.empty());
  EXPECT_DOUBLE_EQ(w->defaults.wall_height, 2.4);
  EXPECT_DOUBLE_EQ(w->defaults.wall_thickness, 0.12);
  EXPECT_EQ(w->defaults.material, Material::kPaint);
}

TEST(ParseWorldTest, PrimitivesTakeTheWorldDefaults) {
  auto w = ParseWorld(WorldJson(R"(,
      "walls": [{"from": [0, 0], "to": [1, 0]}],
      "boxes": [{"center": [0, 1], "size": [1, 1], "z": [0, 1]}],
      "cylinders": [{"center": [2, 2], "radius": 0.1, "z": [0, 1]}],
      "defaults": {"wall_height": 3.0, "wall_thickness": 0.2, "material": "plain"})"),
                      kSource);
  ASSERT_TRUE(w.ok()) << w.status().ToString();
  // "defaults" comes after the walls in the text: it applies all the same.
  EXPECT_DOUBLE_EQ(w->walls[0].thickness, 0.2);
  EXPECT_DOUBLE_EQ(w->walls[0].height, 3.0);
  EXPECT_DOUBLE_EQ(w->walls[0].z0, 0.0);
  EXPECT_EQ(w->walls[0].material, Material::kPlain);
  EXPECT_EQ(w->boxes[0].material, Material::kPlain);
  EXPECT_DOUBLE_EQ(w->boxes[0].yaw, 0.0);
  EXPECT_EQ(w->boxes[0].name, "");
  EXPECT_EQ(w->cylinders[0].material, Material::kPlain);
  EXPECT_EQ(w->floor.material, Material::kPlain);
}

TEST(ParseWorldTest, ExplicitValuesOverrideTheDefaults) {
  auto w = ParseWorld(WorldJson(R"(,
      "defaults": {"wall_height": 3.0, "material": "plain"},
      "walls": [{"from": [0, 0], "to": [1, 0], "thickness": 0.3, "z0": 1.0, "height": 1.5,
                 "material": "glass"}],
      "floor": {"material": "black"})"),
                      kSource);
  ASSERT_TRUE(w.ok()) << w.status().ToString();
  EXPECT_DOUBLE_EQ(w->walls[0].thickness, 0.3);
  EXPECT_DOUBLE_EQ(w->walls[0].z0, 1.0);
  EXPECT_DOUBLE_EQ(w->walls[0].height, 1.5);
  EXPECT_EQ(w->walls[0].material, Material::kGlass);
  EXPECT_EQ(w->floor.material, Material::kBlack);
  EXPECT_DOUBLE_EQ(w->defaults.wall_thickness, 0.12);  // the default of the defaults
}

TEST(ParseWorldTest, DoorPartsTakeTheSpecDefaults) {
  auto w = ParseWorld(WorldJson(R"(,
      "doors": [{"name": "A", "left": [0, 0], "right": [0.9, 0]},
                {"name": "B", "left": [2, 0], "right": [2.9, 0], "leaf": {}, "jambs": {}},
                {"name": "C", "left": [4, 0], "right": [4.9, 0], "header_height": 2.2,
                 "leaf": {"hinge": "right", "open_deg": 0, "side": "-", "thickness": 0.05,
                          "material": "glass"},
                 "jambs": {"depth": 0.2, "width": 0.06}}])"),
                      kSource);
  ASSERT_TRUE(w.ok()) << w.status().ToString();
  const Door& a = w->doors[0];
  EXPECT_DOUBLE_EQ(a.header_height, 2.03);
  EXPECT_FALSE(a.leaf.has_value());
  EXPECT_FALSE(a.jambs.has_value());
  const Door& b = w->doors[1];
  ASSERT_TRUE(b.leaf && b.jambs);
  EXPECT_EQ(b.leaf->hinge, DoorLeaf::Hinge::kLeft);
  EXPECT_DOUBLE_EQ(b.leaf->open_deg, 90);
  EXPECT_EQ(b.leaf->side, +1);
  EXPECT_DOUBLE_EQ(b.leaf->thickness, 0.04);
  EXPECT_EQ(b.leaf->material, Material::kWood);
  EXPECT_DOUBLE_EQ(b.jambs->depth, 0.14);
  EXPECT_DOUBLE_EQ(b.jambs->width, 0.04);
  const Door& c = w->doors[2];
  EXPECT_DOUBLE_EQ(c.header_height, 2.2);
  EXPECT_EQ(c.leaf->hinge, DoorLeaf::Hinge::kRight);
  EXPECT_DOUBLE_EQ(c.leaf->open_deg, 0);
  EXPECT_EQ(c.leaf->side, -1);
  EXPECT_DOUBLE_EQ(c.leaf->thickness, 0.05);
  EXPECT_EQ(c.leaf->material, Material::kGlass);
  EXPECT_DOUBLE_EQ(c.jambs->width, 0.06);
  EXPECT_EQ(w->FindDoor("C"), &w->doors[2]);
}

TEST(ParseWorldTest, PeopleTakeTheirDefaults) {
  auto w = ParseWorld(WorldJson(R"(, "people": [{"path": [[1, 2]]}])"), kSource);
  ASSERT_TRUE(w.ok()) << w.status().ToString();
  const Person& p = w->people[0];
  EXPECT_DOUBLE_EQ(p.radius, 0.25);
  EXPECT_DOUBLE_EQ(p.height, 1.75);
  EXPECT_DOUBLE_EQ(p.speed, 1.0);
  EXPECT_FALSE(p.loop);
  EXPECT_DOUBLE_EQ(p.start_s, 0.0);
  EXPECT_DOUBLE_EQ(p.wait_s, 0.0);
}

TEST(ParseWorldTest, PosesAreXYYawWithTheYawWrapped) {
  auto w =
      ParseWorld(WorldJson(R"(, "goals": [{"name": "g", "pose": [1, 2, 4.71238898]}])"), kSource);
  ASSERT_TRUE(w.ok()) << w.status().ToString();
  EXPECT_DOUBLE_EQ(w->goals[0].pose.x(), 1.0);
  EXPECT_NEAR(w->goals[0].pose.yaw(), -std::numbers::pi / 2, 1e-8);
}

TEST(ParseWorldTest, ZRangesMayGoBelowTheFloorIntoAHole) {
  auto w = ParseWorld(WorldJson(R"(, "boxes": [{"center": [0, 0], "size": [1, 1],
                                                 "z": [-0.15, 0.7]}])"),
                      kSource);
  ASSERT_TRUE(w.ok()) << w.status().ToString();
  EXPECT_DOUBLE_EQ(w->boxes[0].z_bottom, -0.15);
}

// One malformed world and the exact message it must give.
struct BadWorld {
  const char* what;
  std::string text;
  std::string message;
};

std::ostream& operator<<(std::ostream& os, const BadWorld& b) { return os << b.what; }

class BadWorldTest : public ::testing::TestWithParam<BadWorld> {};

TEST_P(BadWorldTest, GivesTheSpecStyleMessage) {
  EXPECT_EQ(ErrorOf(GetParam().text), std::string(kSource) + ": " + GetParam().message);
}

constexpr char kDoorA[] = R"({"name": "A", "left": [0, 0], "right": [0.9, 0]})";

std::string WithDoor(const std::string& door_members) {
  return WorldJson(R"(, "doors": [{"name": "A", "left": [0, 0], "right": [0.9, 0], )" +
                   door_members + "}]");
}

INSTANTIATE_TEST_SUITE_P(
    Messages, BadWorldTest,
    ::testing::Values(
        BadWorld{"point with one number",
                 WorldJson(std::string(R"(, "doors": [)") + kDoorA + "," +
                           R"({"name": "B", "left": [2, 0], "right": [3, 0]},)" +
                           R"({"name": "C", "left": [4], "right": [5, 0]}])"),
                 "doors[2].left: expected [x, y]"},
        BadWorld{"point as an object",
                 WorldJson(R"(, "walls": [{"from": {"x": 0}, "to": [1, 0]}])"),
                 "walls[0].from: expected [x, y]"},
        BadWorld{"misspelt key",
                 WorldJson(R"(, "walls": [{"from": [0, 0], "to": [1, 0], "thikness": 0.1}])"),
                 "walls[0].thikness: unknown key (known keys: from, to, thickness, z0, height, "
                 "material)"},
        BadWorld{"unknown top-level key", WorldJson(R"(, "lights": [])"),
                 "lights: unknown key (known keys: format, name, description, defaults, walls, "
                 "boxes, cylinders, doors, floor, people, starts, goals, door_trials)"},
        BadWorld{"unknown leaf key", WithDoor(R"("leaf": {"angle": 90})"),
                 "doors[0].leaf.angle: unknown key (known keys: hinge, open_deg, side, "
                 "thickness, material)"},
        BadWorld{"unknown jambs key", WithDoor(R"("jambs": {"depth": 0.1, "colour": 1})"),
                 "doors[0].jambs.colour: unknown key (known keys: depth, width)"},
        BadWorld{"unknown hole key",
                 WorldJson(R"(, "floor": {"holes": [{"polygon": [[0, 0], [1, 0], [1, 1]],
                                                     "depth": 0.1, "name": "pit"}]})"),
                 "floor.holes[0].name: unknown key (known keys: polygon, depth)"},
        BadWorld{"unknown defaults key", WorldJson(R"(, "defaults": {"height": 2})"),
                 "defaults.height: unknown key (known keys: wall_height, wall_thickness, "
                 "material)"},
        BadWorld{"format missing", R"({"name": "t"})",
                 R"(format: missing (expected "autochair-world/1"))"},
        BadWorld{"format from the future", R"({"format": "autochair-world/2", "name": "t"})",
                 R"(format: "autochair-world/2" is not supported (expected "autochair-world/1"))"},
        BadWorld{"format not a string", R"({"format": 1, "name": "t"})",
                 "format: expected a string"},
        BadWorld{"name missing", R"({"format": "autochair-world/1"})", "name: missing (required)"},
        BadWorld{"name empty", R"({"format": "autochair-world/1", "name": ""})",
                 "name: must not be empty"},
        BadWorld{"top level not an object", "[1, 2]", "expected a JSON object at the top level"},
        BadWorld{"bad material",
                 WorldJson(R"(, "boxes": [{"center": [0, 0], "size": [1, 1], "z": [0, 1],
                                           "material": "steel"}])"),
                 R"(boxes[0].material: "steel" is not a material (one of paint, wood, fabric, )"
                 "metal, glass, black, plain)"},
        BadWorld{"material not a string", WorldJson(R"(, "floor": {"material": 3})"),
                 "floor.material: expected a material (one of paint, wood, fabric, metal, "
                 "glass, black, plain)"},
        BadWorld{"bad hinge", WithDoor(R"("leaf": {"hinge": "top"})"),
                 R"(doors[0].leaf.hinge: expected "left" or "right", got "top")"},
        BadWorld{"bad side", WithDoor(R"("leaf": {"side": "plus"})"),
                 R"(doors[0].leaf.side: expected "+" or "-", got "plus")"},
        BadWorld{"open_deg too large", WithDoor(R"("leaf": {"open_deg": 200})"),
                 "doors[0].leaf.open_deg: 200 is outside [0, 180]"},
        BadWorld{"open_deg negative", WithDoor(R"("leaf": {"open_deg": -5})"),
                 "doors[0].leaf.open_deg: -5 is outside [0, 180]"},
        BadWorld{"leaf not an object", WithDoor(R"("leaf": true)"),
                 "doors[0].leaf: expected an object"},
        BadWorld{"leaf thickness zero", WithDoor(R"("leaf": {"thickness": 0})"),
                 "doors[0].leaf.thickness: must be > 0, got 0"},
        BadWorld{"jamb width negative", WithDoor(R"("jambs": {"width": -0.04})"),
                 "doors[0].jambs.width: must be > 0, got -0.04"},
        BadWorld{"header height zero", WithDoor(R"("header_height": 0)"),
                 "doors[0].header_height: must be > 0, got 0"},
        BadWorld{"door of zero width",
                 WorldJson(R"(, "doors": [{"name": "A", "left": [1, 1], "right": [1, 1]}])"),
                 "doors[0]: left and right are the same point (the clear width must be > 0)"},
        BadWorld{"door without a name",
                 WorldJson(R"(, "doors": [{"left": [0, 0], "right": [1, 0]}])"),
                 "doors[0].name: missing (required)"},
        BadWorld{"door right missing", WorldJson(R"(, "doors": [{"name": "A", "left": [0, 0]}])"),
                 "doors[0].right: missing (required)"},
        BadWorld{"duplicate door names",
                 WorldJson(std::string(R"(, "doors": [)") + kDoorA + "," + kDoorA + "]"),
                 R"(doors[1].name: "A" is already the name of doors[0])"},
        BadWorld{"door trial for a missing door",
                 WorldJson(std::string(R"(, "doors": [)") + kDoorA +
                           R"(], "door_trials": [{"door": "A", "start": [0, 1, 0]},
                                                 {"door": "Z", "start": [0, 1, 0]}])"),
                 R"(door_trials[1].door: no door named "Z")"},
        BadWorld{"door trial start of two numbers",
                 WorldJson(std::string(R"(, "doors": [)") + kDoorA +
                           R"(], "door_trials": [{"door": "A", "start": [0, 1]}])"),
                 "door_trials[0].start: expected [x, y, yaw]"},
        BadWorld{"pose of two numbers", WorldJson(R"(, "starts": [{"name": "s", "pose": [1, 2]}])"),
                 "starts[0].pose: expected [x, y, yaw]"},
        BadWorld{"pose with a string",
                 WorldJson(R"(, "goals": [{"name": "g", "pose": [1, 2, "north"]}])"),
                 "goals[0].pose: expected [x, y, yaw] of finite numbers"},
        BadWorld{"duplicate goal names", WorldJson(R"(, "goals": [{"name": "g", "pose": [0, 0, 0]},
                                           {"name": "h", "pose": [0, 0, 0]},
                                           {"name": "g", "pose": [1, 0, 0]}])"),
                 R"(goals[2].name: "g" is already the name of goals[0])"},
        BadWorld{"start without a pose", WorldJson(R"(, "starts": [{"name": "s"}])"),
                 "starts[0].pose: missing (required)"},
        BadWorld{"negative wall thickness",
                 WorldJson(R"(, "walls": [{"from": [0, 0], "to": [1, 0], "thickness": -0.1}])"),
                 "walls[0].thickness: must be > 0, got -0.1"},
        BadWorld{"zero wall height default", WorldJson(R"(, "defaults": {"wall_height": 0})"),
                 "defaults.wall_height: must be > 0, got 0"},
        BadWorld{"wall of zero length", WorldJson(R"(, "walls": [{"from": [1, 1], "to": [1, 1]}])"),
                 "walls[0]: from and to are the same point"},
        BadWorld{"wall bottom above its top",
                 WorldJson(R"(, "walls": [{"from": [0, 0], "to": [1, 0], "z0": 2.5}])"),
                 "walls[0]: z0 2.5 must be below height 2.4"},
        BadWorld{"wall height a string",
                 WorldJson(R"(, "walls": [{"from": [0, 0], "to": [1, 0], "height": "2.4"}])"),
                 "walls[0].height: expected a number"},
        BadWorld{"number as a boolean",
                 WorldJson(R"(, "cylinders": [{"center": [0, 0], "radius": true, "z": [0, 1]}])"),
                 "cylinders[0].radius: expected a number"},
        BadWorld{"z range upside down",
                 WorldJson(R"(, "boxes": [{"center": [0, 0], "size": [1, 1], "z": [0.74, 0.7]}])"),
                 "boxes[0].z: bottom 0.74 must be below top 0.7"},
        BadWorld{"z range of one number",
                 WorldJson(R"(, "cylinders": [{"center": [0, 0], "radius": 0.1, "z": [1]}])"),
                 "cylinders[0].z: expected [bottom, top]"},
        BadWorld{"box of zero width",
                 WorldJson(R"(, "boxes": [{"center": [0, 0], "size": [1, 0], "z": [0, 1]}])"),
                 "boxes[0].size: length and width must be > 0, got [1, 0]"},
        BadWorld{"box without z", WorldJson(R"(, "boxes": [{"center": [0, 0], "size": [1, 1]}])"),
                 "boxes[0].z: missing (required)"},
        BadWorld{"negative radius",
                 WorldJson(R"(, "cylinders": [{"center": [0, 0], "radius": -1, "z": [0, 1]}])"),
                 "cylinders[0].radius: must be > 0, got -1"},
        BadWorld{
            "hole of two points",
            WorldJson(R"(, "floor": {"holes": [{"polygon": [[0, 0], [1, 0]], "depth": 0.1}]})"),
            "floor.holes[0].polygon: expected at least 3 points, got 2"},
        BadWorld{"hole on a line",
                 WorldJson(R"(, "floor": {"holes": [{"polygon": [[0, 0], [1, 0], [2, 0]],
                                                     "depth": 0.1}]})"),
                 "floor.holes[0].polygon: encloses no area"},
        BadWorld{"hole point malformed",
                 WorldJson(R"(, "floor": {"holes": [{"polygon": [[0, 0], [1, 0], [1]],
                                                     "depth": 0.1}]})"),
                 "floor.holes[0].polygon[2]: expected [x, y]"},
        BadWorld{"hole of no depth",
                 WorldJson(R"(, "floor": {"holes": [{"polygon": [[0, 0], [1, 0], [1, 1]],
                                                     "depth": 0}]})"),
                 "floor.holes[0].depth: must be > 0, got 0"},
        BadWorld{"person with an empty path", WorldJson(R"(, "people": [{"path": []}])"),
                 "people[0].path: expected at least 1 point"},
        BadWorld{"person without a path", WorldJson(R"(, "people": [{"name": "p"}])"),
                 "people[0].path: missing (required)"},
        BadWorld{"person walking backwards",
                 WorldJson(R"(, "people": [{"path": [[0, 0]], "speed": -1}])"),
                 "people[0].speed: must be >= 0, got -1"},
        BadWorld{"negative wait", WorldJson(R"(, "people": [{"path": [[0, 0]], "wait_s": -2}])"),
                 "people[0].wait_s: must be >= 0, got -2"},
        BadWorld{"loop not a boolean",
                 WorldJson(R"(, "people": [{"path": [[0, 0]], "loop": "yes"}])"),
                 "people[0].loop: expected true or false"},
        BadWorld{"list not an array", WorldJson(R"(, "walls": {"from": [0, 0]})"),
                 "walls: expected an array"},
        BadWorld{"element not an object", WorldJson(R"(, "boxes": [[0, 0]])"),
                 "boxes[0]: expected an object"},
        BadWorld{"floor not an object", WorldJson(R"(, "floor": "paint")"),
                 "floor: expected an object"},
        BadWorld{"description not a string", WorldJson(R"(, "description": 7)"),
                 "description: expected a string"}));

TEST(ParseWorldTest, MalformedJsonNamesTheFileAndTheByte) {
  const std::string message = ErrorOf(R"({"format": "autochair-world/1",})");
  EXPECT_THAT(message, StartsWith("worlds/x.json: malformed JSON at byte 32 (line 1, column 32): "
                                  "syntax error"));
  EXPECT_THAT(ErrorOf("{\n  \"name\" \"t\"\n}"),
              StartsWith("worlds/x.json: malformed JSON at byte 14 (line 2, column 12): "));
  EXPECT_THAT(ErrorOf(""), HasSubstr("worlds/x.json: malformed JSON at byte 1"));
}

TEST(ParseWorldTest, NumbersTooLargeForADoubleAreMalformed) {
  EXPECT_EQ(ErrorOf(WorldJson(R"(, "walls": [{"from": [1e999, 0], "to": [1, 0]}])")),
            "worlds/x.json: malformed JSON at byte 66: number overflow parsing '1e999'");
}

TEST(ParseWorldTest, TheFirstProblemInReadingOrderIsReported) {
  // Both walls are wrong; the message is about the first.
  EXPECT_THAT(ErrorOf(WorldJson(R"(, "walls": [{"from": [0], "to": [1, 0]},
                                               {"from": [0, 0], "to": [1]}])")),
              HasSubstr("walls[0].from"));
}

class LoadWorldFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("world_loader_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }

  std::filesystem::path dir_;
};

TEST_F(LoadWorldFileTest, ReadsAFile) {
  auto w = LoadWorldFile(Write("ok.json", kSpecExample));
  ASSERT_TRUE(w.ok()) << w.status().ToString();
  EXPECT_EQ(w->name, "door-a-hinged");
}

TEST_F(LoadWorldFileTest, ErrorsNameThePath) {
  const std::string path = Write("bad.json", WorldJson(R"(, "walls": [{"from": [0, 0]}])"));
  auto w = LoadWorldFile(path);
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.status().code(), "invalid_world");
  EXPECT_EQ(w.status().message(), path + ": walls[0].to: missing (required)");
}

TEST_F(LoadWorldFileTest, AMissingFileIsNotFound) {
  const std::string path = (dir_ / "absent.json").string();
  auto w = LoadWorldFile(path);
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.status().code(), "world_not_found");
  EXPECT_THAT(w.status().message(), MatchesRegex(".*absent\\.json.*No such file.*"));
}

TEST_F(LoadWorldFileTest, ADirectoryIsNotAWorld) {
  auto w = LoadWorldFile(dir_.string());
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.status().code(), "world_not_found");
  EXPECT_THAT(w.status().message(), HasSubstr("is a directory"));
}

}  // namespace
}  // namespace autochair::hw::sim
