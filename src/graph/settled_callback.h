#pragma once
// Ends a Ceres solve once a step changes the cost (1/2 chi^2) by at most `tolerance`: a
// successful step that small (settled: with 0.005, a step of 0.1 sigma along its direction; the
// next one would be ~1e-5), or a rejected one whose increase is within the cost's rounding
// (~1e-5 for 1e4-1e5 residuals of positions at 6e6 m). Without it, Ceres' relative tolerances
// went on with such steps: on sim_drive_a half the batch's iterations and 4-10 of every window
// epoch's were spent there.
#include <ceres/iteration_callback.h>

#include <cmath>

namespace slipguard::graph {

class SettledCallback : public ceres::IterationCallback {
 public:
  explicit SettledCallback(double tolerance) : tolerance_(tolerance) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
    if (it.iteration > 0 && std::abs(it.cost_change) <= tolerance_) {
      settled_ = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }
  bool settled() const { return settled_; }

 private:
  double tolerance_;
  bool settled_ = false;
};

}  // namespace slipguard::graph
