#pragma once
// The factors of one GNSS epoch and between two states, as both smoothers build them (the batch
// problem over the whole session, graph/session_problem.h, and the sliding window,
// graph/window_smoother.h): one function each, so the two modes cannot drift apart.
#include "slipguard/core/time.h"
#include "slipguard/gnss/types.h"
#include "slipguard/graph/ambiguity_arc.h"
#include "slipguard/graph/imu_session.h"
#include "slipguard/graph/session_observations.h"

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace slipguard::graph {

/// The state at one GNSS epoch: position and velocity (ECEF) of the antenna (GNSS-only) or of
/// the fused IMU; with an IMU also the attitude body->ECEF (Eigen quaternion order x, y, z, w)
/// and the biases [gyro rad/s, accel m/s^2] (parameter blocks only in IMU sessions).
struct NavState {
  GpsTime time;
  double position[3] = {0, 0, 0};
  double velocity[3] = {0, 0, 0};
  double attitude[4] = {0, 0, 0, 1};
  double bias[6] = {0, 0, 0, 0, 0, 0};
};

enum class FactorKind { Code, Carrier, Doppler, Motion, Imu, BiasWalk, AttitudeWalk, StatePrior, AmbiguityPrior, AmbiguityHold,
                        Atmosphere };
const char* toString(FactorKind kind);

struct FactorRecord {
  FactorKind kind = FactorKind::Code;
  int epoch = -1;        // state index (the later one for motion factors)
  gnss::SatId sat, ref;  // satellite pair (DD factors)
  std::string signal;    // rover code ("C1C", "L1C", "D1C")
  int arc = -1, refArc = -1;
  double sigma = 1.0;    // of the unwhitened residual (m, m/s or cycles)
  ceres::ResidualBlockId block = nullptr;
};

/// A factor's residual after a solve: unwhitened (its own units), normalised (in sigmas),
/// and the weight the robust loss gives it (1 inside the quadratic region).
struct FactorResidual {
  double residual = 0, normalized = 0, weight = 1;
};

/// Evaluates one factor at the problem's current values; `loss` is its robust loss when active
/// (nullptr: weight 1).
FactorResidual evaluateFactor(const ceres::Problem& problem, const FactorRecord& factor,
                              const ceres::LossFunction* loss);

/// The parameter blocks of one state the GNSS factors act on. GNSS-only: the antenna's position
/// and velocity (attitude null); with an IMU the fused IMU's, the factors then carry the lever
/// arm (body frame, IMU -> antenna) and the bias-corrected body rate of the epoch.
struct GnssStateBlocks {
  double* position = nullptr;
  double* velocity = nullptr;
  double* attitude = nullptr;
  Eigen::Vector3d leverArm = Eigen::Vector3d::Zero();
  Eigen::Vector3d bodyRate = Eigen::Vector3d::Zero();
};

/// The robust losses of the code, carrier and Doppler factors (the problem does not own them).
struct GnssLosses {
  ceres::LossFunction* code = nullptr;
  ceres::LossFunction* carrier = nullptr;
  ceres::LossFunction* doppler = nullptr;
};

/// The losses a problem's GNSS factors are added with, switchable between plain least squares
/// (a first solve from states metres off) and Huber (code, Doppler) / Cauchy (carrier), scaled in
/// sigmas. They must outlive the problem (declare them before it).
class GnssRobustLosses {
 public:
  GnssRobustLosses(double codeHuberK, double carrierCauchyC, double dopplerHuberK);
  void setRobust(bool robust);
  bool robust() const { return robust_; }
  GnssLosses losses() const { return {code_.get(), carrier_.get(), doppler_.get()}; }
  /// The loss acting on a factor of `kind` now (nullptr: plain, or a kind without one).
  const ceres::LossFunction* activeLossOf(FactorKind kind) const;

 private:
  double codeK_, carrierC_, dopplerK_;
  std::unique_ptr<ceres::LossFunctionWrapper> code_, carrier_, doppler_;
  bool robust_ = false;
};

/// Estimated atmosphere states of one epoch the DD code and carrier factors carry
/// (factors/dd_atmosphere_terms.h): each satellite's single-differenced slant ionosphere (m at
/// f_L1; null function or null block: not estimated) and the relative zenith wet delay
/// (rover - base, m; null: not estimated), mapped by Niell's wet function at `latitude` (rad).
struct AtmosphereBlocks {
  std::function<double*(const gnss::SatId&)> ionosphere;
  double* wetZenith = nullptr;
  double latitude = 0.0;
};

/// The arc (and its parameter block) of a satellite's carrier of the epoch, by (sat, rover code).
using ArcOfCarrier = std::map<std::pair<gnss::SatId, std::string>, int>;
using AmbiguityBlock = std::function<double*(int arc)>;

/// Adds the DD code, carrier and Doppler factors of `epoch` (state index k) to `problem` and
/// returns their records (carrier factors name their arcs). `atmosphere` (optional): the
/// estimated atmosphere the code and carrier factors carry.
std::vector<FactorRecord> addGnssEpochFactors(ceres::Problem& problem, const SessionEpoch& epoch, int k,
                                              const GnssStateBlocks& state, const GnssLosses& losses,
                                              const ArcOfCarrier& arcOf, const AmbiguityBlock& ambiguity,
                                              const AtmosphereBlocks* atmosphere = nullptr);

/// The IMU's preintegration from state a's time to b's at the linearisation bias `bias`.
std::shared_ptr<ins::ImuPreintegration> preintegrateBetween(const ImuSession& imu, const NavState& a, const NavState& b,
                                                            const ins::ImuBias& bias);
/// The preintegrated IMU factor's cost function between a and b (gravity at their midpoint).
ceres::CostFunction* imuFactorCost(std::shared_ptr<const ins::ImuPreintegration> pre, const NavState& a, const NavState& b);
/// Adds the IMU factor and the bias random walk between states a and b (records: epoch k).
std::vector<FactorRecord> addImuFactors(ceres::Problem& problem, const ImuSession& imu,
                                        std::shared_ptr<const ins::ImuPreintegration> pre, NavState& a, NavState& b, int k);
/// The weak priors of an IMU session's first state: attitude (per body axis, rad) and biases.
std::vector<FactorRecord> addInitialStatePriors(ceres::Problem& problem, NavState& s, int k, const Eigen::Quaterniond& attitude,
                                                const ins::ImuBias& bias, const Eigen::Vector3d& attitudeSigma,
                                                double gyroBiasSigma, double accelBiasSigma);

/// The weak prior on an arc's SD ambiguity, centred at its current value: it pins each system's
/// and signal's common shift, which no double difference sees (graph/session_problem.h).
FactorRecord addAmbiguityPrior(ceres::Problem& problem, AmbiguityArc& arc, double sigmaCycles);

/// Across a gap of the IMU log (no preintegration): the white-noise-acceleration factor on
/// position and velocity, the attitude random walk (density attitudeQ, rad^2/s) and the bias
/// random walk between IMU states a and b (records: epoch k).
std::vector<FactorRecord> addImuGapFactors(ceres::Problem& problem, const ImuSession& imu, NavState& a, NavState& b, int k,
                                           double motionQHorizontal, double motionQVertical, double attitudeQ);

/// The white-noise-acceleration factor between GNSS-only states a and b (record epoch k = b's).
FactorRecord addMotionFactor(ceres::Problem& problem, NavState& a, NavState& b, int k, double qHorizontal,
                             double qVertical);

}  // namespace slipguard::graph
