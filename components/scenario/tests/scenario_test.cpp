// Scenario files (autotrans-scenario/1): loading every field, save/load round trip,
// and the exact key, line and message of each kind of bad input.
#include "autotrans/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

namespace autotrans::scenario {
namespace {

namespace fs = std::filesystem;

// A fresh directory under the test temp dir.
fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::absolute(fs::path(::testing::TempDir()) / ("scenario_test_" + name))
                           .lexically_normal();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write_text(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::trunc);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

constexpr const char* kFull =
    "format: autotrans-scenario/1\n"                                                 // 1
    "name: gap-017\n"                                                                // 2
    "seed: 17\n"                                                                     // 3
    "bounds:\n"                                                                      // 4
    "  min: [-1.0, -4.0, 0.0]\n"                                                     // 5
    "  max: [12.0, 4.0, 3.0]\n"                                                      // 6
    "start:\n"                                                                       // 7
    "  payload: [0.0, 0.0, 1.0]\n"                                                   // 8
    "  yaw: 0.25\n"                                                                  // 9
    "goal:\n"                                                                        // 10
    "  payload: [10.0, 0.0, 1.2]\n"                                                  // 11
    "  yaw: -1.5\n"                                                                  // 12
    "limits:\n"                                                                      // 13
    "  v_max: 2.5\n"                                                                 // 14
    "  a_max: 10\n"                                                                  // 15
    "obstacles:\n"                                                                   // 16
    "  - box: {min: [4.8, -4.0, 0.0], max: [5.2, 4.0, 3.0]}\n"                       // 17
    "  - box: {center: [7.0, 1.0, 1.5], size: [0.6, 0.8, 3.0], yaw: 30}\n"           // 18
    "  - cylinder: {center: [3.0, 1.0], radius: 0.3, z: [0.0, 3.0]}\n"               // 19
    "  - sphere: {center: [8.0, -1.0, 1.0], radius: 0.4}\n"                          // 20
    "  - octomap: {file: ../maps/tiny.bt, offset: [0.5, -0.25, 0]}\n";               // 21

// The full example, written as DIR/case/full.yaml with a (placeholder) map at
// DIR/maps/tiny.bt; load_scenario only checks that the map file exists.
fs::path write_full_example(const fs::path& dir) {
  write_text(dir / "maps" / "tiny.bt", "placeholder");
  const fs::path file = dir / "case" / "full.yaml";
  write_text(file, kFull);
  return file;
}

TEST(ScenarioLoad, FullExampleHasEveryField) {
  const fs::path dir = temp_dir("full");
  const Scenario s = load_scenario(write_full_example(dir).string());

  EXPECT_EQ(s.format, "autotrans-scenario/1");
  EXPECT_EQ(s.name, "gap-017");
  ASSERT_TRUE(s.seed.has_value());
  EXPECT_EQ(*s.seed, 17u);
  EXPECT_EQ(s.bounds.min, Eigen::Vector3d(-1.0, -4.0, 0.0));
  EXPECT_EQ(s.bounds.max, Eigen::Vector3d(12.0, 4.0, 3.0));
  EXPECT_EQ(s.start.payload, Eigen::Vector3d(0.0, 0.0, 1.0));
  EXPECT_EQ(s.start.yaw, 0.25);
  EXPECT_EQ(s.goal.payload, Eigen::Vector3d(10.0, 0.0, 1.2));
  EXPECT_EQ(s.goal.yaw, -1.5);
  ASSERT_TRUE(s.limits.v_max.has_value());
  ASSERT_TRUE(s.limits.a_max.has_value());
  EXPECT_EQ(*s.limits.v_max, 2.5);
  EXPECT_EQ(*s.limits.a_max, 10.0);
  EXPECT_EQ(s.limits.v_max_or(3.0), 2.5);
  EXPECT_EQ(s.limits.a_max_or(7.0), 10.0);

  ASSERT_EQ(s.obstacles.size(), 5u);
  const auto* box = std::get_if<AxisAlignedBox>(&s.obstacles[0]);
  ASSERT_NE(box, nullptr);
  EXPECT_EQ(box->min, Eigen::Vector3d(4.8, -4.0, 0.0));
  EXPECT_EQ(box->max, Eigen::Vector3d(5.2, 4.0, 3.0));

  const auto* turned = std::get_if<TurnedBox>(&s.obstacles[1]);
  ASSERT_NE(turned, nullptr);
  EXPECT_EQ(turned->center, Eigen::Vector3d(7.0, 1.0, 1.5));
  EXPECT_EQ(turned->size, Eigen::Vector3d(0.6, 0.8, 3.0));
  EXPECT_EQ(turned->yaw_deg, 30.0);  // degrees as in the file, not radians

  const auto* cylinder = std::get_if<Cylinder>(&s.obstacles[2]);
  ASSERT_NE(cylinder, nullptr);
  EXPECT_EQ(cylinder->center, Eigen::Vector2d(3.0, 1.0));
  EXPECT_EQ(cylinder->radius, 0.3);
  EXPECT_EQ(cylinder->z_min, 0.0);
  EXPECT_EQ(cylinder->z_max, 3.0);

  const auto* sphere = std::get_if<Sphere>(&s.obstacles[3]);
  ASSERT_NE(sphere, nullptr);
  EXPECT_EQ(sphere->center, Eigen::Vector3d(8.0, -1.0, 1.0));
  EXPECT_EQ(sphere->radius, 0.4);

  const auto* octomap = std::get_if<OctomapFile>(&s.obstacles[4]);
  ASSERT_NE(octomap, nullptr);
  // Relative to the scenario file's directory (DIR/case), not the working directory.
  EXPECT_EQ(octomap->file, (dir / "maps" / "tiny.bt").string());
  EXPECT_TRUE(fs::path(octomap->file).is_absolute());
  EXPECT_EQ(octomap->offset, Eigen::Vector3d(0.5, -0.25, 0.0));

  EXPECT_STREQ(kind_name(s.obstacles[0]), "box");
  EXPECT_STREQ(kind_name(s.obstacles[1]), "box");
  EXPECT_STREQ(kind_name(s.obstacles[2]), "cylinder");
  EXPECT_STREQ(kind_name(s.obstacles[3]), "sphere");
  EXPECT_STREQ(kind_name(s.obstacles[4]), "octomap");
}

TEST(ScenarioLoad, OptionalFieldsDefault) {
  const fs::path dir = temp_dir("minimal");
  const fs::path file = dir / "minimal.yaml";
  write_text(file,
             "format: autotrans-scenario/1\nname: m\nbounds: {min: [0, 0, 0], max: [1, 2, 3]}\n"
             "start: {payload: [0.5, 0.5, 0.5]}\ngoal: {payload: [0.25, 1.5, 2.5]}\n");
  const Scenario s = load_scenario(file.string());
  EXPECT_FALSE(s.seed.has_value());
  EXPECT_EQ(s.start.yaw, 0.0);
  EXPECT_EQ(s.goal.yaw, 0.0);
  EXPECT_FALSE(s.limits.v_max.has_value());
  EXPECT_FALSE(s.limits.a_max.has_value());
  EXPECT_FALSE(s.vehicle.has_value());
  EXPECT_EQ(s.limits.v_max_or(3.0), 3.0);  // unset: the vehicle's own
  EXPECT_EQ(s.limits.a_max_or(4.0), 4.0);
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_EQ(s.goal.payload, Eigen::Vector3d(0.25, 1.5, 2.5));
}

TEST(ScenarioLoad, ConformanceExampleLowCeiling) {
  const std::string file =
      std::string(AUTOTRANS_SOURCE_DIR) + "/tests/conformance/scenarios/low_ceiling.yaml";
  const Scenario s = load_scenario(file);
  EXPECT_EQ(s.name, "low-ceiling");
  EXPECT_EQ(s.bounds.min, Eigen::Vector3d(-5.0, -5.0, 0.0));
  EXPECT_EQ(s.bounds.max, Eigen::Vector3d(5.0, 5.0, 4.0));
  EXPECT_EQ(s.goal.payload, Eigen::Vector3d(2.0, 0.0, 1.0));
  ASSERT_EQ(s.obstacles.size(), 1u);
  const auto* box = std::get_if<AxisAlignedBox>(&s.obstacles[0]);
  ASSERT_NE(box, nullptr);
  EXPECT_EQ(box->min.z(), 2.3);
  EXPECT_EQ(box->max.z(), 2.5);
}

TEST(ScenarioSave, RoundTripOfFullExampleIntoAnotherDirectory) {
  const fs::path dir = temp_dir("roundtrip");
  const Scenario loaded = load_scenario(write_full_example(dir).string());
  const fs::path saved = dir / "elsewhere" / "deeper" / "saved.yaml";
  fs::create_directories(saved.parent_path());
  save_scenario(loaded, saved.string());
  const Scenario again = load_scenario(saved.string());
  EXPECT_EQ(again, loaded);
  // The map path is written relative to the new file.
  std::ifstream in(saved);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("../../maps/tiny.bt"), std::string::npos) << text;
}

TEST(ScenarioSave, RoundTripOfAwkwardValuesIsExact) {
  const fs::path dir = temp_dir("awkward");
  write_text(dir / "map.ot", "placeholder");
  Scenario s;
  s.name = "quote \" backslash \\ colon: # hash, tab\t";
  s.seed = 18446744073709551615ull;  // largest uint64
  s.bounds.min = {-1.0 / 3.0, -1e-17, -0.1};
  s.bounds.max = {1e6 + 0.1, 2.0 / 3.0, 3.0000000000000004};
  s.start.payload = {0.1 + 0.2, 1e-300, 0.0};
  s.start.yaw = std::numbers::pi;
  s.goal.payload = {1e6, 0.5, 3.0};
  s.goal.yaw = -std::numbers::pi / 7.0;
  s.limits.a_max = 9.81;  // v_max left unset
  s.obstacles.push_back(AxisAlignedBox{{0.1, 0.2, 0.3}, {0.4, 0.5, 0.6}});
  s.obstacles.push_back(TurnedBox{{1.0 / 7.0, 2.0, 3.0}, {0.3, 0.7, 1.1}, -123.456789012345});
  s.obstacles.push_back(Cylinder{{5.5, -0.01}, 1.0 / 9.0, -0.3, 2.7});
  s.obstacles.push_back(Sphere{{2.0, 0.1, 1.0}, 5e-3});
  s.obstacles.push_back(OctomapFile{(dir / "map.ot").string(), {1e-9, -2.5, 0.0}});
  const fs::path file = dir / "out.yaml";
  save_scenario(s, file.string());
  const Scenario again = load_scenario(file.string());
  EXPECT_EQ(again.name, s.name);
  EXPECT_EQ(again.seed, s.seed);
  EXPECT_FALSE(again.limits.v_max.has_value());
  EXPECT_EQ(again.bounds.min.x(), -1.0 / 3.0);
  EXPECT_EQ(again, s);
}

TEST(ScenarioSave, RefusesAnInvalidScenarioWithoutWriting) {
  const fs::path dir = temp_dir("save_invalid");
  Scenario s;
  s.name = "bad";
  s.bounds.min = {0, 0, 0};
  s.bounds.max = {1, 1, 1};
  s.start.payload = {0.5, 0.5, 0.5};
  s.goal.payload = {0.5, 0.5, 2.0};  // above bounds.max.z
  const fs::path file = dir / "never.yaml";
  try {
    save_scenario(s, file.string());
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "goal.payload");
    EXPECT_EQ(e.file(), "");
    EXPECT_EQ(e.line(), 0);
  }
  EXPECT_FALSE(fs::exists(file));
}

// ---- Bad input ----

// Lines 1..11 of a valid file; cases replace or append lines.
std::string base_lines(const std::string& obstacles =
                           "  - sphere: {center: [5, 5, 2], radius: 0.5}\n") {
  return "format: autotrans-scenario/1\n"  // 1
         "name: t\n"                        // 2
         "bounds:\n"                        // 3
         "  min: [0, 0, 0]\n"               // 4
         "  max: [10, 10, 5]\n"             // 5
         "start:\n"                         // 6
         "  payload: [1, 1, 1]\n"           // 7
         "goal:\n"                          // 8
         "  payload: [9, 9, 1]\n"           // 9
         "obstacles:\n" +                   // 10
         obstacles;                         // 11...
}

std::string replace_line(const std::string& text, int line, const std::string& with) {
  std::string out;
  int current = 1;
  std::size_t begin = 0;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    const std::string row = text.substr(begin, end - begin);
    out += (current == line ? with : row) + "\n";
    ++current;
    begin = end + 1;
  }
  return out;
}

struct Expected {
  std::string key;
  int line;
  std::string message;  // what() == FILE:LINE: 'key': message
};

void expect_error(const std::string& name, const std::string& text, const Expected& expected) {
  const fs::path dir = temp_dir("bad_" + name);
  const fs::path file = dir / (name + ".yaml");
  write_text(file, text);
  try {
    load_scenario(file.string());
    ADD_FAILURE() << name << ": expected ScenarioError for\n" << text;
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), file.string()) << name;
    EXPECT_EQ(e.key(), expected.key) << name << ": " << e.what();
    EXPECT_EQ(e.line(), expected.line) << name << ": " << e.what();
    EXPECT_EQ(std::string(e.what()), file.string() + ":" + std::to_string(expected.line) + ": '" +
                                         expected.key + "': " + expected.message)
        << name;
  }
}

TEST(ScenarioErrors, ValidBaseLoads) {
  const fs::path dir = temp_dir("base");
  write_text(dir / "base.yaml", base_lines());
  const Scenario s = load_scenario((dir / "base.yaml").string());
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(std::get<Sphere>(s.obstacles[0]).radius, 0.5);
}

TEST(ScenarioErrors, UnknownKeyIsATypo) {
  expect_error("typo_nested", replace_line(base_lines(), 7, "  paylod: [1, 1, 1]"),
               {"start.paylod", 7, "unknown key (expected one of: payload, yaw)"});
  expect_error("typo_top", replace_line(base_lines(), 10, "obstacle:"),
               {"obstacle", 10,
                "unknown key (expected one of: format, name, seed, bounds, start, goal, limits, "
                "vehicle, obstacles)"});
  expect_error("typo_obstacle",
               base_lines("  - sphere: {center: [5, 5, 2], radius: 0.5}\n"
                          "  - cylinder: {center: [1, 2], radius: 0.5, height: [0, 1]}\n"),
               {"obstacles[1].cylinder.height", 12,
                "unknown key (expected one of: center, radius, z)"});
  expect_error("typo_limits", base_lines() + "limits:\n  vmax: 2\n",
               {"limits.vmax", 13, "unknown key (expected one of: v_max, a_max)"});
}

TEST(ScenarioErrors, MissingRequiredKeyNamesKeyAndEnclosingLine) {
  expect_error("missing_max", replace_line(base_lines(), 5, "  # no max"),
               {"bounds.max", 3, "missing required key"});
  expect_error("missing_payload", replace_line(base_lines(), 9, "  yaw: 1.0"),
               {"goal.payload", 8, "missing required key"});
  expect_error("missing_name", replace_line(base_lines(), 2, "# no name"),
               {"name", 1, "missing required key"});
  expect_error("missing_radius",
               base_lines("  - sphere: {center: [5, 5, 2]}\n"),
               {"obstacles[0].sphere.radius", 11, "missing required key"});
}

TEST(ScenarioErrors, WrongFormatString) {
  // format on line 2, so the line is not the default 1
  std::string text = base_lines();
  text = replace_line(text, 1, "name: first");
  text = replace_line(text, 2, "format: autotrans-scenario/2");
  expect_error("format", text,
               {"format", 2, "expected 'autotrans-scenario/1', got 'autotrans-scenario/2'"});
}

TEST(ScenarioErrors, WrongType) {
  expect_error("text_radius", base_lines("  - sphere: {center: [5, 5, 2], radius: big}\n"),
               {"obstacles[0].sphere.radius", 11, "expected a number, got 'big'"});
  expect_error("quoted_number", base_lines("  - sphere: {center: [5, 5, 2], radius: \"0.5\"}\n"),
               {"obstacles[0].sphere.radius", 11, "expected a number, got the quoted text '0.5'"});
  expect_error("scalar_for_list", replace_line(base_lines(), 4, "  min: 3"),
               {"bounds.min", 4, "expected a list of 3 numbers [x, y, z], got '3'"});
  expect_error("short_list", replace_line(base_lines(), 7, "  payload: [1, 1]"),
               {"start.payload", 7, "expected a list of 3 numbers [x, y, z], got 2 items"});
  expect_error("element", replace_line(base_lines(), 4, "  min: [0, x, 0]"),
               {"bounds.min[1]", 4, "expected a number, got 'x'"});
  expect_error("seed", replace_line(base_lines(), 2, "name: t\nseed: -3"),
               {"seed", 3, "expected a non-negative integer, got '-3'"});
  expect_error("obstacles_map", replace_line(base_lines(), 11, "  sphere: 1"),
               {"obstacles", 10, "expected a list, got a mapping"});
}

TEST(ScenarioErrors, NonFiniteNumbers) {
  expect_error("nan", base_lines("  - sphere: {center: [5, 5, 2], radius: .nan}\n"),
               {"obstacles[0].sphere.radius", 11, "must be finite, got '.nan'"});
  expect_error("inf", replace_line(base_lines(), 5, "  max: [10, .inf, 5]"),
               {"bounds.max[1]", 5, "must be finite, got '.inf'"});
  expect_error("minus_inf", replace_line(base_lines(), 7, "  payload: [1, 1, -.Inf]"),
               {"start.payload[2]", 7, "must be finite, got '-.Inf'"});
  expect_error("overflow", replace_line(base_lines(), 9, "  payload: [9, 9, 1e999]"),
               {"goal.payload[2]", 9, "expected a number, got '1e999'"});
}

TEST(ScenarioErrors, NonPositiveSizes) {
  expect_error("negative_radius", base_lines("  - sphere: {center: [5, 5, 2], radius: -0.5}\n"),
               {"obstacles[0].sphere.radius", 11, "must be positive, got -0.5"});
  expect_error("zero_cylinder_radius",
               base_lines("  - sphere: {center: [5, 5, 2], radius: 0.5}\n"
                          "  - cylinder: {center: [1, 2], radius: 0, z: [0, 1]}\n"),
               {"obstacles[1].cylinder.radius", 12, "must be positive, got 0"});
  expect_error("negative_size",
               base_lines("  - box: {center: [5, 5, 2], size: [1, -2, 1], yaw: 10}\n"),
               {"obstacles[0].box.size", 11, "must be positive, got -2"});
  expect_error("negative_limit", base_lines() + "limits:\n  a_max: -4\n",
               {"limits.a_max", 13, "must be positive, got -4"});
}

TEST(ScenarioErrors, MinAboveMax) {
  expect_error("bounds_inverted", replace_line(base_lines(), 4, "  min: [0, 0, 6]"),
               {"bounds.max", 5, "must be above bounds.min on every axis"});
  expect_error("box_inverted",
               base_lines("  - sphere: {center: [5, 5, 2], radius: 0.5}\n"
                          "  - box: {min: [1, 1, 1], max: [2, 0.5, 2]}\n"),
               {"obstacles[1].box.max", 12, "must be above min on every axis"});
  expect_error("cylinder_z", base_lines("  - cylinder: {center: [1, 2], radius: 0.5, z: [3, 1]}\n"),
               {"obstacles[0].cylinder.z", 11, "expected [lo, hi] with lo < hi"});
}

TEST(ScenarioErrors, ObstacleItemWithTwoKeys) {
  expect_error("two_keys",
               base_lines("  - sphere: {center: [5, 5, 2], radius: 0.5}\n"
                          "  - sphere: {center: [5, 5, 2], radius: 0.5}\n"
                          "    box: {min: [1, 1, 1], max: [2, 2, 2]}\n"),
               {"obstacles[1]", 12,
                "each obstacle has exactly one key: box, cylinder, sphere or octomap, got 2 keys "
                "(sphere, box)"});
  expect_error("box_both_forms",
               base_lines("  - box: {min: [1, 1, 1], max: [2, 2, 2], yaw: 5}\n"),
               {"obstacles[0].box", 11,
                "a box is either {min, max} or {center, size, yaw}, not both"});
  expect_error("unknown_kind", base_lines("  - cone: {center: [1, 1, 1]}\n"),
               {"obstacles[0].cone", 11,
                "unknown key (expected one of: box, cylinder, sphere, octomap)"});
}

TEST(ScenarioErrors, StartOrGoalOutsideBounds) {
  expect_error("start_outside", replace_line(base_lines(), 7, "  payload: [1, 1, 7]"),
               {"start.payload", 7, "outside bounds [0, 0, 0] .. [10, 10, 5]"});
  expect_error("goal_outside", replace_line(base_lines(), 9, "  payload: [-0.001, 9, 1]"),
               {"goal.payload", 9, "outside bounds [0, 0, 0] .. [10, 10, 5]"});
}

TEST(ScenarioErrors, MissingOctomapFileNamesTheFileKey) {
  expect_error("octomap_missing",
               base_lines("  - sphere: {center: [5, 5, 2], radius: 0.5}\n"
                          "  - octomap: {file: nowhere.bt}\n"),
               {"obstacles[1].octomap.file", 12,
                "no such file: " + (temp_dir("bad_octomap_missing") / "nowhere.bt").string()});
}

TEST(ScenarioErrors, UnreadableFile) {
  const fs::path dir = temp_dir("unreadable");
  const std::string missing = (dir / "does_not_exist.yaml").string();
  try {
    load_scenario(missing);
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), missing);
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.key(), "");
    EXPECT_EQ(std::string(e.what()), missing + ": cannot open the scenario file");
  }
}

// Found by tests/fuzz (fuzz_mission, "scenario: ."): a directory opens, then reading it
// threw std::ios_base::failure, which escaped as another exception than ScenarioError.
TEST(ScenarioErrors, ADirectoryIsAScenarioError) {
  const fs::path dir = temp_dir("a_directory");
  try {
    load_scenario(dir.string());
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(dir.string() + ": cannot read the scenario file", 0), 0u) << e.what();
  }
}

TEST(ScenarioErrors, YamlSyntaxErrorHasLine) {
  const fs::path dir = temp_dir("syntax");
  const fs::path file = dir / "syntax.yaml";
  write_text(file, replace_line(base_lines(), 5, "  max: [10, 10, 5"));
  try {
    load_scenario(file.string());
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "");
    EXPECT_GE(e.line(), 5);
    EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos) << e.what();
  }
}

TEST(ScenarioErrors, ValidateScenarioHasNoFileOrLine) {
  Scenario s;
  s.name = "code";
  s.bounds.min = {0, 0, 0};
  s.bounds.max = {4, 4, 4};
  s.start.payload = {1, 1, 1};
  s.goal.payload = {2, 2, 2};
  EXPECT_NO_THROW(validate_scenario(s));
  s.obstacles.push_back(Sphere{{1, 1, 1}, -1.0});
  try {
    validate_scenario(s);
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.file(), "");
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.key(), "obstacles[0].sphere.radius");
    EXPECT_EQ(std::string(e.what()), "'obstacles[0].sphere.radius': must be positive, got -1");
  }
  s.obstacles.back() = TurnedBox{{1, 1, 1}, {1, 1, 1}, std::nan("")};
  try {
    validate_scenario(s);
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.key(), "obstacles[0].box.yaw");
  }
}

TEST(ScenarioErrors, MessageFormat) {
  const ScenarioError e("dir/file.yaml", 42, "obstacles[3].sphere.radius", "must be positive");
  EXPECT_EQ(std::string(e.what()), "dir/file.yaml:42: 'obstacles[3].sphere.radius': must be positive");
  EXPECT_EQ(e.line(), 42);
  const ScenarioError no_line("f.yaml", 0, "k", "m");
  EXPECT_EQ(std::string(no_line.what()), "f.yaml: 'k': m");
  const ScenarioError no_key("f.yaml", 3, "", "m");
  EXPECT_EQ(std::string(no_key.what()), "f.yaml:3: m");
}

// `vehicle: FILE` (the extension of docs/formats.md): relative to the scenario file,
// absolute once loaded, written relative to the new file, and a missing file is an error.
TEST(ScenarioLoad, VehicleFileIsResolvedAndRoundTrips) {
  const fs::path dir = temp_dir("vehicle");
  write_text(dir / "vehicles" / "long_cable.yaml", "cable_length: 1.0\n");
  write_text(dir / "case" / "with_vehicle.yaml", base_lines() + "vehicle: ../vehicles/long_cable.yaml\n");
  const Scenario loaded = load_scenario((dir / "case" / "with_vehicle.yaml").string());
  ASSERT_TRUE(loaded.vehicle.has_value());
  EXPECT_EQ(*loaded.vehicle, (dir / "vehicles" / "long_cable.yaml").string());
  const fs::path saved = dir / "other" / "deeper" / "saved.yaml";
  fs::create_directories(saved.parent_path());
  save_scenario(loaded, saved.string());
  EXPECT_EQ(load_scenario(saved.string()), loaded);
  std::ifstream in(saved);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("vehicle: \"../../vehicles/long_cable.yaml\""), std::string::npos) << text;
  // Without the key there is no vehicle file: the tool's own applies.
  write_text(dir / "plain.yaml", base_lines());
  EXPECT_FALSE(load_scenario((dir / "plain.yaml").string()).vehicle.has_value());
  expect_error("vehicle_missing", base_lines() + "vehicle: nowhere.yaml\n",
               {"vehicle", 12, "no such file: " + (temp_dir("bad_vehicle_missing") / "nowhere.yaml").string()});
}

}  // namespace
}  // namespace autotrans::scenario
