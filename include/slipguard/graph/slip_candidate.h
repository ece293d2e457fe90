#pragma once
// A slip candidate: a detector's claim that the carrier of one arc jumps by a (not yet known)
// integer from one epoch on. Candidates come from the graph's residuals after a solve
// (graph/residual_step_screen.h) and from the IMU-predicted innovation test
// (graph/imu_innovation_screen.h); the slip stage (graph/slip_stage.h) splits the arc there,
// estimates the jump and repairs it, keeps the new arc, or rejects the candidate.
#include <cmath>
#include <limits>
#include <string>

namespace slipguard::graph {

struct SlipCandidate {
  int arc = -1;          // the problem's arc that the slip is in (before the split)
  int epoch = -1;        // session epoch index from which the jump holds
  std::string detector;  // "residual_step", "imu_innovation", ...
  double statistic = 0;  // the detector's test statistic and threshold, in the same units
  double threshold = 0;
  double jumpCycles = std::numeric_limits<double>::quiet_NaN();  // the detector's own estimate, where it has one
};

}  // namespace slipguard::graph
