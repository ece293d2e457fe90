#pragma once
// Ends a Ceres solve once a step changes the cost (1/2 chi^2) by at most `tolerance`: a
// successful step that small (settled: with 0.005, a step of 0.1 sigma along its direction; the
// next one would be ~1e-5). Without it, Ceres' relative tolerances went on with steps at the
// cost's rounding (~1e-5 for 1e4-1e5 residuals of positions at 6e6 m), most of them rejected:
// on sim_drive_a half the batch's iterations and 4-10 of every window epoch's were spent there.
#include <ceres/iteration_callback.h>

#include <cmath>

namespace slipguard::graph {

//
//
// Only an accepted step whose model also predicted no more (predicted = actual / relative
// decrease), while Levenberg-Marquardt's trust region has not shrunk below where it started: a
// small change from a step the damping kept small, or one far below what the model promised (a
// problem crawling towards its minimum), is not settled; Ceres' own tolerances then decide.
class SettledCallback : public ceres::IterationCallback {
 public:
  SettledCallback(double tolerance, double initialTrustRegionRadius)
      : tolerance_(tolerance), initialRadius_(initialTrustRegionRadius) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
    if (it.iteration == 0 || !it.step_is_successful || it.trust_region_radius < initialRadius_) return ceres::SOLVER_CONTINUE;
    const double predicted = it.relative_decrease > 0.0 ? it.cost_change / it.relative_decrease : 0.0;
    if (std::abs(it.cost_change) <= tolerance_ && predicted <= 2.0 * tolerance_) {
      settled_ = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }
  bool settled() const { return settled_; }

 private:
  double tolerance_, initialRadius_;
  bool settled_ = false;
};

}  // namespace slipguard::graph
