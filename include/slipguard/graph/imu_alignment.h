#pragma once
// Initial attitude and gyro bias of an IMU session, from the data alone (no mounting
// assumption: the board may sit at any angle in the vehicle).
//
// Over consecutive GNSS epochs k, k+1 the IMU's specific force, rotated by the gyros into the
// body frame of the first epoch (b_k = int dR(t) f dt), must equal the GNSS velocity change
// without gravity and Coriolis in the ECEF frame of the first epoch:
//   C_0 b_k = a_k = exp([w_ie]x (t_k - t_0)) (dv_k - g dt + 2 w_ie x v dt).
// C_0 is the rotation that best maps all b_k onto a_k (Wahba's problem, solved by SVD). Standing
// still, b_k and a_k are all gravity: roll and pitch are found, heading is not; the vehicle's
// horizontal accelerations and turns give the heading. So the intervals used run from the start
// until `headingExcitation` (m/s)^2 of horizontal velocity change have been seen and for at most
// `maxWindowS` (the gyro bias, ~30 deg/h after calibration, turns dR by 1 deg in two minutes).
// Where the session starts standing still (GNSS speed below staticSpeed for at least
// minStaticS), the gyro bias is the mean rate there minus the Earth rate in the body frame.
#include "slipguard/graph/imu_session.h"
#include "slipguard/graph/session_observations.h"

#include <Eigen/Geometry>

#include <vector>

namespace slipguard::graph {

struct ImuAlignmentOptions {
  double staticSpeed = 0.2;        // m/s
  double minStaticS = 5.0;
  double headingExcitation = 20.0;  // (m/s)^2: sum of squared horizontal velocity changes
  double maxWindowS = 120.0;
};

struct ImuAlignment {
  std::vector<Eigen::Quaterniond> attitude;  // body->ECEF per epoch of the session
  ins::ImuBias bias = ins::ImuBias::Zero();   // gyro from the static start; accel 0
  bool staticStart = false;
  double staticSeconds = 0.0;
  bool headingObserved = false;  // enough horizontal excitation in the window
  int intervals = 0;             // epoch intervals used
  double windowSeconds = 0.0;
};

/// Throws slipguard::Error when fewer than two epochs have a GNSS velocity inside the IMU span.
ImuAlignment alignImu(const ImuSession& imu, const Session& session, const ImuAlignmentOptions& options = {});

}  // namespace slipguard::graph
