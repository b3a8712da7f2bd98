// config/planner.yaml against the schema: it lists every key with the default, unknown
// keys and bad values are errors naming file, line and key, overrides apply.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "autotrans/planner/planner.hpp"
#include "autotrans/runtime/params.hpp"

namespace autotrans::planner {
namespace {

const std::string kConfig = std::string(AUTOTRANS_SOURCE_DIR) + "/config/planner.yaml";

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(PlannerParams, ConfigFileListsEveryKeyWithTheStructDefault) {
  const runtime::ParamSchema schema = PlannerParams::schema();
  runtime::Params from_file(schema);
  from_file.load_file(kConfig);
  const runtime::Params defaults(schema);
  int keys = 0;
  for (const auto& [key, entry] : schema.entries()) {
    ++keys;
    EXPECT_NE(from_file.origin(key), "default") << key << " missing from config/planner.yaml";
    if (entry.kind == runtime::ParamSchema::Kind::Number) {
      EXPECT_EQ(from_file.number(key), defaults.number(key)) << key;
    } else if (entry.kind == runtime::ParamSchema::Kind::Integer) {
      EXPECT_EQ(from_file.integer(key), defaults.integer(key)) << key;
    }
  }
  EXPECT_GE(keys, 40);
  const PlannerParams loaded = PlannerParams::from_file(kConfig, {});
  const PlannerParams built;
  EXPECT_EQ(loaded.optimizer.cost.time_weight, built.optimizer.cost.time_weight);
  EXPECT_EQ(loaded.astar.max_expansions, built.astar.max_expansions);
  EXPECT_NO_THROW(loaded.validate());
}

TEST(PlannerParams, UnknownKeyIsAnErrorWithFileLineAndKey) {
  const std::string path = write_temp("planner_typo.yaml", "cost:\n  tme_weight: 3.0\n");
  try {
    PlannerParams::from_file(path, {});
    FAIL() << "no error for an unknown key";
  } catch (const runtime::ConfigError& error) {
    EXPECT_EQ(error.file(), path);
    EXPECT_EQ(error.line(), 2);
    EXPECT_EQ(error.key(), "cost.tme_weight");
  }
}

TEST(PlannerParams, OutOfRangeValueAndBadOverrideNameTheKey) {
  const std::string path = write_temp("planner_range.yaml", "esdf:\n  resolution: -1.0\n");
  try {
    PlannerParams::from_file(path, {});
    FAIL() << "no error for a negative resolution";
  } catch (const runtime::ConfigError& error) {
    EXPECT_EQ(error.line(), 2);
    EXPECT_EQ(error.key(), "esdf.resolution");
  }
  try {
    PlannerParams::from_file(kConfig, {"cost.time_weight=fast"});
    FAIL() << "no error for a non-number override";
  } catch (const runtime::ConfigError& error) {
    EXPECT_EQ(error.key(), "cost.time_weight");
  }
}

TEST(PlannerParams, OverridesApplyAndCrossFieldRulesAreChecked) {
  const PlannerParams p =
      PlannerParams::from_file(kConfig, {"cost.time_weight=123.5", "retries.count=4"});
  EXPECT_EQ(p.optimizer.cost.time_weight, 123.5);
  EXPECT_EQ(p.retry.count, 4);
  try {
    PlannerParams::from_file(kConfig, {"pieces.min=9", "pieces.max=8"});
    FAIL() << "no error for pieces.min > pieces.max";
  } catch (const runtime::ConfigError& error) {
    EXPECT_EQ(error.key(), "pieces.max");
  }
  PlannerParams bad;
  bad.retry.weight_factor = 0.5;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace autotrans::planner
