#include <gtest/gtest.h>

#include <cmath>

#include "autotrans/control_reference/figure_eight.hpp"
#include "autotrans/control_reference/reference_sampler.hpp"

using namespace autotrans;
using control_reference::ReferenceSampler;

TEST(ReferenceSampler, HoverIsTheModelsHoverState) {
  const nmpc::ModelParams model;
  const nmpc::PayloadModel payload_model(model);
  const ReferenceSampler sampler(model);
  std::vector<nmpc::ReferencePoint> nodes(21);
  const Eigen::Vector3d payload(0.5, -1.0, 1.2);
  sampler.hover(payload, 0.3, nodes);
  const nmpc::State expected = payload_model.hover_state(payload, 0.3);
  for (const auto& node : nodes) {
    EXPECT_LT(nmpc::state_difference(node.state, expected).norm(), 1e-12);
    EXPECT_NEAR(node.input(0), (model.quad_mass + model.payload_mass) * model.gravity, 1e-12);
    EXPECT_LT(node.input.tail<3>().norm(), 1e-12);
  }
}

// The reference is a solution of the NMPC's own model: its time derivative (central
// differences along the trajectory) equals the model's x_dot at (x_ref, u_ref).
TEST(ReferenceSampler, ReferenceSatisfiesTheNmpcModelAlongTheFigureEight) {
  const nmpc::ModelParams model;
  const nmpc::PayloadModel payload_model(model);
  const ReferenceSampler sampler(model);
  control_reference::FigureEightParams params;
  params.max_speed = 4.0;
  params.max_acceleration = 5.7;
  const control_reference::FigureEight eight(params);
  const planner::PayloadTrajectory trajectory = eight.trajectory();
  const double h = 1e-4;
  double worst = 0;
  for (double t = 0.5; t < eight.duration() - 0.5; t += 0.77) {
    const nmpc::ReferencePoint point = sampler.at(trajectory, 0.0, t);
    const nmpc::State fd =
        (sampler.at(trajectory, 0.0, t + h).state - sampler.at(trajectory, 0.0, t - h).state) / (2 * h);
    const nmpc::State model_rate = payload_model.derivative(point.state, point.input, nmpc::ExternalForces{});
    worst = std::max(worst, (fd - model_rate).cwiseAbs().maxCoeff() / std::max(1.0, model_rate.norm()));
  }
  std::printf("worst relative mismatch of reference rate vs model: %.2e\n", worst);
  EXPECT_LT(worst, 1e-4);
}

TEST(ReferenceSampler, SampleFillsNodesAtStageTimesAndClampsBeyondTheEnd) {
  const nmpc::ModelParams model;
  const ReferenceSampler sampler(model);
  control_reference::FigureEightParams params;
  const control_reference::FigureEight eight(params);
  const planner::PayloadTrajectory trajectory = eight.trajectory();
  std::vector<nmpc::ReferencePoint> nodes(21);
  sampler.sample(trajectory, 0.0, 2.0, 0.04, nodes);
  for (size_t k = 0; k < nodes.size(); ++k)
    EXPECT_LT((nodes[k].state.segment<3>(nmpc::index::kPayloadPosition) - eight.derivative(2.0 + 0.04 * k, 0)).norm(),
              1e-7);
  sampler.sample(trajectory, 0.0, eight.duration() + 5.0, 0.04, nodes);
  const nmpc::State hover = nmpc::PayloadModel(model).hover_state(params.centre, 0.0);
  EXPECT_LT(nmpc::state_difference(nodes.back().state, hover).norm(), 1e-6);
}

TEST(ReferenceSampler, ZxyYawRecoversTheHeadingOfATiltedAttitude) {
  for (double yaw : {-2.5, -0.4, 0.0, 1.1, 3.0}) {
    const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()) *
                                 Eigen::AngleAxisd(-0.5, Eigen::Vector3d::UnitY());
    EXPECT_NEAR(control_reference::zxy_yaw(q), yaw, 1e-12);
  }
}
