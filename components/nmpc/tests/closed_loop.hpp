// Closed loop for the NMPC tests and benchmark: the NMPC's own model as the plant,
// integrated with RK4 at 1 ms, the controller running every `control_period` seconds
// (feedback, hold the input, shift, new reference, prepare).
#pragma once

#include <cmath>
#include <functional>
#include <vector>

#include "autotrans/nmpc/nmpc.hpp"

namespace autotrans::nmpc::test {

// Reference of nodes k = 0..N at times t + k step.
using ReferenceFunction = std::function<void(double t, std::vector<ReferencePoint>& out)>;

class ClosedLoop {
 public:
  ClosedLoop(const NmpcParams& params, const State& start, ReferenceFunction reference)
      : plant_(params.model), nmpc_(params), reference_(std::move(reference)), state_(start),
        nodes_(static_cast<size_t>(params.horizon + 1)) {
    reference_(0.0, nodes_);
    nmpc_.set_reference(nodes_);
    nmpc_.initialize(state_);
    nmpc_.prepare();
  }

  void set_plant_forces(const ExternalForces& forces) { plant_forces_ = forces; }
  Nmpc& controller() { return nmpc_; }
  const State& state() const { return state_; }
  double time() const { return time_; }
  const Input& last_input() const { return input_; }

  // One control period; returns the input applied.
  const Input& step() {
    input_ = nmpc_.feedback(state_);
    const int substeps = static_cast<int>(std::lround(control_period / plant_step));
    for (int i = 0; i < substeps; ++i) state_ = plant_.rk4_step(state_, input_, plant_forces_, plant_step);
    time_ += substeps * plant_step;
    nmpc_.shift(control_period);
    reference_(time_, nodes_);
    nmpc_.set_reference(nodes_);
    nmpc_.prepare();
    return input_;
  }

  static constexpr double control_period = 0.01;  // s
  static constexpr double plant_step = 0.001;     // s

 private:
  PayloadModel plant_;
  Nmpc nmpc_;
  ReferenceFunction reference_;
  ExternalForces plant_forces_;
  State state_;
  Input input_ = Input::Zero();
  std::vector<ReferencePoint> nodes_;
  double time_ = 0;
};

// Hover at payload position p: every node the same.
inline ReferenceFunction hover_reference(const PayloadModel& model, const Eigen::Vector3d& payload_position) {
  ReferencePoint point{model.hover_state(payload_position, 0), model.hover_input()};
  return [point](double, std::vector<ReferencePoint>& out) { std::fill(out.begin(), out.end(), point); };
}

}  // namespace autotrans::nmpc::test
