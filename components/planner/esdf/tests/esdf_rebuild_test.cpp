// Esdf::rebuild: the field a fresh constructor would build, whatever was built before,
// and nothing changed when the input is refused.
#include <gtest/gtest.h>

#include <stdexcept>

#include "esdf_test_support.hpp"

namespace autotrans::planner {
namespace {

using Eigen::Vector3d;

// Same lattice, same size, every voxel value the same bits.
void expect_same_field(const Esdf& a, const Esdf& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  ASSERT_EQ(a.origin(), b.origin()) << what;
  ASSERT_EQ(a.resolution(), b.resolution()) << what;
  int differing = 0;
  for (int k = 0; k < a.size().z(); ++k)
    for (int j = 0; j < a.size().y(); ++j)
      for (int i = 0; i < a.size().x(); ++i) differing += a.voxel_value(i, j, k) != b.voxel_value(i, j, k);
  EXPECT_EQ(differing, 0) << what;
}

scenario::World two_solids(double shift) {
  return testing::room_world({scenario::AxisAlignedBox{Vector3d(1.0 + shift, 1.0, 0.0), Vector3d(2.2 + shift, 1.6, 2.4)},
                              scenario::Sphere{Vector3d(4.2, 3.4 - shift, 1.1), 0.5}});
}

TEST(EsdfRebuild, EqualsAFreshBuildAfterLargerSmallerAndOtherRegions) {
  const scenario::World first = two_solids(0.0), second = two_solids(0.37);
  const WorldOccupancy first_solids(first), second_solids(second);
  const EsdfParams params{0.1, 2.0};
  Esdf field(first_solids, Vector3d(0.5, 0.5, 0.0), Vector3d(3.0, 2.5, 2.0), params);
  struct Case {
    const WorldOccupancy* solids;
    Vector3d lo, hi;
    EsdfParams params;
    const char* what;
  };
  const Case cases[] = {
      {&first_solids, Vector3d(-1, -1, -1), Vector3d(7, 6, 4), params, "larger region"},
      {&first_solids, Vector3d(1.5, 1.5, 0.5), Vector3d(3.5, 3.0, 1.5), params, "smaller region"},
      {&second_solids, Vector3d(0.2, 0.3, 0.0), Vector3d(5.5, 4.5, 2.5), params, "other solids"},
      {&second_solids, Vector3d(0.2, 0.3, 0.0), Vector3d(5.5, 4.5, 2.5), {0.07, 3.0}, "other resolution"},
      {&first_solids, Vector3d(1.0, 1.0, 0.0), Vector3d(1.3, 1.2, 0.2), params, "tiny region"},
  };
  for (const Case& c : cases) {
    field.rebuild(*c.solids, c.lo, c.hi, c.params);
    expect_same_field(field, Esdf(*c.solids, c.lo, c.hi, c.params), c.what);
  }

  // The plain-grid form, after a world-built field of another size.
  OccupancyGrid grid;
  grid.reset(Vector3d(0.4, 0.2, 0.1), 0.1, Eigen::Vector3i(30, 20, 12));
  second_solids.rasterize(grid);
  field.rebuild(grid, params);
  expect_same_field(field, Esdf(grid, params), "plain grid");
  EXPECT_LT(field.distance(Vector3d(4.2, 3.03, 1.1)), 0.0);  // inside the shifted sphere
}

TEST(EsdfRebuild, RefusedInputLeavesTheFieldAsItWas) {
  const scenario::World world = two_solids(0.0);
  const WorldOccupancy solids(world);
  const EsdfParams params{0.1, 2.0};
  Esdf field(solids, Vector3d(0.5, 0.5, 0.0), Vector3d(3.0, 2.5, 2.0), params);
  const Esdf before = field;
  EXPECT_THROW(field.rebuild(solids, Vector3d(0, 0, 0), Vector3d(4, 4, 2), {0.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(field.rebuild(solids, Vector3d(3, 0, 0), Vector3d(1, 4, 2), params), std::invalid_argument);
  EXPECT_THROW(field.rebuild(solids, Vector3d(20, 20, 20), Vector3d(21, 21, 21), params), std::invalid_argument);
  OccupancyGrid thin;
  thin.reset(Vector3d::Zero(), 0.1, Eigen::Vector3i(10, 1, 10));
  EXPECT_THROW(field.rebuild(thin, params), std::invalid_argument);
  OccupancyGrid wrong_size;
  wrong_size.reset(Vector3d::Zero(), 0.1, Eigen::Vector3i(10, 10, 10));
  wrong_size.occupied.pop_back();
  EXPECT_THROW(field.rebuild(wrong_size, params), std::invalid_argument);
  expect_same_field(field, before, "after refused rebuilds");
}

}  // namespace
}  // namespace autotrans::planner
