#include "slipguard/graph/epoch_factors.h"

#include "factors/antenna_lever_arm.h"
#include "factors/attitude_prior_factor.h"
#include "factors/attitude_random_walk_factor.h"
#include "factors/bias_random_walk_factor.h"
#include "factors/dd_atmosphere_terms.h"
#include "factors/dd_carrier_factor.h"
#include "factors/dd_doppler_factor.h"
#include "factors/dd_pseudorange_factor.h"
#include "factors/imu_preintegration_factor.h"
#include "factors/prior_factor.h"
#include "factors/white_noise_acceleration_factor.h"
#include "slipguard/core/constants.h"
#include "slipguard/core/earth.h"
#include "slipguard/core/frames.h"
#include "slipguard/gnss/niell_mapping.h"

#include <cmath>

namespace slipguard::graph {
namespace {

using gnss::DdObservable;

// DD of the model terms that do not depend on the rover position: the base ranges (range
// rates) and the troposphere difference, as the factors' baseTerm.
// With antennas, the DD of the phase-centre corrections (rover - base) of the set's band too.
double baseTermOf(const SatelliteGeometry& s, const SatelliteGeometry& r, const gnss::DoubleDifferenceSet& set) {
  if (set.observable == DdObservable::Doppler) return s.baseRangeRate - r.baseRangeRate;
  const std::size_t band = static_cast<std::size_t>(set.band - '0') % s.antennaRange.size();
  const double model = (s.roverTroposphere - s.baseTroposphere) - (r.roverTroposphere - r.baseTroposphere) +
                       (s.antennaRange[band] - r.antennaRange[band]);
  return (s.baseRange - r.baseRange) - model;
}

// Adds a DD code or carrier cost with the estimated atmosphere's terms appended (its
// coefficients per factors/dd_atmosphere_terms.h); without any, the cost as it is.
ceres::ResidualBlockId addWithAtmosphere(ceres::Problem& problem, ceres::CostFunction* cost, ceres::LossFunction* loss,
                                         std::vector<double*> blocks, const AtmosphereBlocks* atmosphere,
                                         const gnss::DoubleDifferenceSet& set, std::size_t i, const SatelliteGeometry& s,
                                         const SatelliteGeometry& r, double sigma) {
  std::vector<double> coefficients;
  if (atmosphere && set.observable != DdObservable::Doppler) {
    const bool carrier = set.observable == DdObservable::Carrier;
    double* ionoSat = atmosphere->ionosphere ? atmosphere->ionosphere(set.sats[i]) : nullptr;
    double* ionoRef = atmosphere->ionosphere ? atmosphere->ionosphere(set.reference) : nullptr;
    if (ionoSat && ionoRef) {
      const double fSat = constants::kSpeedOfLight / set.wavelengthOf(set.sats[i]);
      const double fRef = constants::kSpeedOfLight / set.referenceWavelength;
      coefficients.push_back(factors::ionosphereCoefficient(fSat, carrier));
      coefficients.push_back(-factors::ionosphereCoefficient(fRef, carrier));
      blocks.push_back(ionoSat);
      blocks.push_back(ionoRef);
    }
    if (atmosphere->wetZenith) {
      coefficients.push_back(gnss::niellWetMapping(s.elevation, atmosphere->latitude) -
                             gnss::niellWetMapping(r.elevation, atmosphere->latitude));
      blocks.push_back(atmosphere->wetZenith);
    }
  }
  if (!coefficients.empty()) cost = new factors::DdAtmosphereTerms(cost, coefficients, sigma);
  return problem.AddResidualBlock(cost, loss, blocks);
}

}  // namespace

std::vector<FactorRecord> addGnssEpochFactors(ceres::Problem& problem, const SessionEpoch& epoch, int k,
                                              const GnssStateBlocks& state, const GnssLosses& losses,
                                              const ArcOfCarrier& arcOf, const AmbiguityBlock& ambiguity,
                                              const AtmosphereBlocks* atmosphere) {
  std::vector<FactorRecord> records;
  std::size_t count = 0;
  for (const auto& set : epoch.sets) count += set.size();
  records.reserve(count);
  for (const auto& set : epoch.sets) {
    const auto refGeometry = epoch.geometry.find(set.reference);
    if (refGeometry == epoch.geometry.end()) continue;
    for (std::size_t i = 0; i < set.size(); ++i) {
      const auto geometry = epoch.geometry.find(set.sats[i]);
      if (geometry == epoch.geometry.end()) continue;
      const Eigen::Index ii = static_cast<Eigen::Index>(i);
      factors::DdSatellites sats;
      sats.sat = geometry->second.roverSat;
      sats.ref = refGeometry->second.roverSat;
      sats.satVelocity = geometry->second.roverSatVelocity;
      sats.refVelocity = refGeometry->second.roverSatVelocity;
      const double observed = set.metres(ii);
      const double sigma = std::sqrt(set.covarianceMetres(ii, ii));
      const double baseTerm = baseTermOf(geometry->second, refGeometry->second, set);
      FactorRecord record;
      record.epoch = k;
      record.sat = set.sats[i];
      record.ref = set.reference;
      record.signal = set.code;
      record.sigma = sigma;
      switch (set.observable) {
        case DdObservable::Code: {
          record.kind = FactorKind::Code;
          const factors::DoubleDifferencedPseudorangeFactor f(sats, observed, baseTerm, sigma);
          auto add = [&](ceres::CostFunction* cost, std::vector<double*> blocks) {
            return addWithAtmosphere(problem, cost, losses.code, std::move(blocks), atmosphere, set, i, geometry->second,
                                     refGeometry->second, sigma);
          };
          record.block = state.attitude ? add(factors::LeverArmPseudorangeFactor::Create(f, state.leverArm), {state.position, state.attitude})
                                        : add(factors::DoubleDifferencedPseudorangeFactor::Create(sats, observed, baseTerm, sigma),
                                              {state.position});
          break;
        }
        case DdObservable::Doppler: {
          record.kind = FactorKind::Doppler;
          const factors::DoubleDifferencedDopplerFactor f(sats, observed, baseTerm, sigma);
          record.block =
              state.attitude ? problem.AddResidualBlock(
                             factors::LeverArmDopplerFactor::Create(f, state.leverArm, state.bodyRate),
                             losses.doppler, state.position, state.velocity, state.attitude)
                       : problem.AddResidualBlock(factors::DoubleDifferencedDopplerFactor::Create(sats, observed, baseTerm, sigma),
                                                    losses.doppler, state.position, state.velocity);
          break;
        }
        case DdObservable::Carrier: {
          record.kind = FactorKind::Carrier;
          record.arc = arcOf.at({set.sats[i], set.code});
          record.refArc = arcOf.at({set.reference, set.code});
          // Each satellite's own wavelength (they differ only for GLONASS FDMA).
          const double lambdaSat = set.wavelengthOf(set.sats[i]), lambdaRef = set.wavelengthOf(set.reference);
          const factors::DoubleDifferencedCarrierFactor f(sats, observed, baseTerm, lambdaSat, lambdaRef, sigma);
          auto add = [&](ceres::CostFunction* cost, std::vector<double*> blocks) {
            return addWithAtmosphere(problem, cost, losses.carrier, std::move(blocks), atmosphere, set, i, geometry->second,
                                     refGeometry->second, sigma);
          };
          record.block =
              state.attitude ? add(factors::LeverArmCarrierFactor::Create(f, state.leverArm),
                                   {state.position, state.attitude, ambiguity(record.arc), ambiguity(record.refArc)})
                             : add(factors::DoubleDifferencedCarrierFactor::Create(sats, observed, baseTerm, lambdaSat, lambdaRef, sigma),
                                   {state.position, ambiguity(record.arc), ambiguity(record.refArc)});
          break;
        }
      }
      records.push_back(record);
    }
  }
  return records;
}

FactorRecord addMotionFactor(ceres::Problem& problem, NavState& a, NavState& b, int k, double qHorizontal,
                             double qVertical) {
  const double dt = b.time - a.time;
  const Geodetic g = ecefToGeodetic(Eigen::Map<const Eigen::Vector3d>(a.position));
  const Eigen::Matrix3d R_ecef_enu = rotationEcefToEnu(g.lat, g.lon).transpose();
  FactorRecord record;
  record.kind = FactorKind::Motion;
  record.epoch = k;
  record.block = problem.AddResidualBlock(factors::WhiteNoiseAccelerationFactor::Create(dt, qHorizontal, qVertical, R_ecef_enu),
                                          nullptr, a.position, a.velocity, b.position, b.velocity);
  return record;
}

GnssRobustLosses::GnssRobustLosses(double codeHuberK, double carrierCauchyC, double dopplerHuberK)
    : codeK_(codeHuberK),
      carrierC_(carrierCauchyC),
      dopplerK_(dopplerHuberK),
      code_(std::make_unique<ceres::LossFunctionWrapper>(nullptr, ceres::TAKE_OWNERSHIP)),
      carrier_(std::make_unique<ceres::LossFunctionWrapper>(nullptr, ceres::TAKE_OWNERSHIP)),
      doppler_(std::make_unique<ceres::LossFunctionWrapper>(nullptr, ceres::TAKE_OWNERSHIP)) {}

void GnssRobustLosses::setRobust(bool robust) {
  if (robust == robust_) return;  // (called every epoch by the window: no new losses then)
  robust_ = robust;
  code_->Reset(robust ? new ceres::HuberLoss(codeK_) : nullptr, ceres::TAKE_OWNERSHIP);
  carrier_->Reset(robust ? new ceres::CauchyLoss(carrierC_) : nullptr, ceres::TAKE_OWNERSHIP);
  doppler_->Reset(robust ? new ceres::HuberLoss(dopplerK_) : nullptr, ceres::TAKE_OWNERSHIP);
}

const ceres::LossFunction* GnssRobustLosses::activeLossOf(FactorKind kind) const {
  if (!robust_) return nullptr;
  switch (kind) {
    case FactorKind::Code: return code_.get();
    case FactorKind::Carrier: return carrier_.get();
    case FactorKind::Doppler: return doppler_.get();
    default: return nullptr;
  }
}

std::shared_ptr<ins::ImuPreintegration> preintegrateBetween(const ImuSession& imu, const NavState& a, const NavState& b,
                                                            const ins::ImuBias& bias) {
  return std::make_shared<ins::ImuPreintegration>(ins::preintegrate(imu.samplesOver(a.time, b.time), a.time, b.time, bias, imu.noise));
}

ceres::CostFunction* imuFactorCost(std::shared_ptr<const ins::ImuPreintegration> pre, const NavState& a, const NavState& b) {
  const Eigen::Vector3d mid =
      0.5 * (Eigen::Map<const Eigen::Vector3d>(a.position) + Eigen::Map<const Eigen::Vector3d>(b.position));
  return factors::ImuPreintegrationFactor::Create(std::move(pre), normalGravityEcef(mid));
}

namespace {

// The bias random walk between IMU states a and b (with the IMU factor, or across an IMU gap).
FactorRecord addBiasWalk(ceres::Problem& problem, const ImuSession& imu, NavState& a, NavState& b, int k) {
  FactorRecord record;
  record.kind = FactorKind::BiasWalk;
  record.epoch = k;
  record.block = problem.AddResidualBlock(
      new factors::BiasRandomWalkFactor(b.time - a.time, imu.gyroRandomWalk, imu.accelRandomWalk), nullptr, a.bias, b.bias);
  return record;
}

}  // namespace

std::vector<FactorRecord> addImuFactors(ceres::Problem& problem, const ImuSession& imu,
                                        std::shared_ptr<const ins::ImuPreintegration> pre, NavState& a, NavState& b, int k) {
  FactorRecord imuFactor;
  imuFactor.kind = FactorKind::Imu;
  imuFactor.epoch = k;
  imuFactor.block = problem.AddResidualBlock(imuFactorCost(std::move(pre), a, b), nullptr, a.position, a.attitude,
                                             a.velocity, a.bias, b.position, b.attitude, b.velocity);
  return {imuFactor, addBiasWalk(problem, imu, a, b, k)};
}

std::vector<FactorRecord> addImuGapFactors(ceres::Problem& problem, const ImuSession& imu, NavState& a, NavState& b, int k,
                                           double motionQHorizontal, double motionQVertical, double attitudeQ) {
  const FactorRecord motion = addMotionFactor(problem, a, b, k, motionQHorizontal, motionQVertical);
  FactorRecord attitudeWalk;
  attitudeWalk.kind = FactorKind::AttitudeWalk;
  attitudeWalk.epoch = k;
  attitudeWalk.block = problem.AddResidualBlock(factors::AttitudeRandomWalkFactor::Create(b.time - a.time, attitudeQ),
                                                nullptr, a.attitude, b.attitude);
  return {motion, attitudeWalk, addBiasWalk(problem, imu, a, b, k)};
}

std::vector<FactorRecord> addInitialStatePriors(ceres::Problem& problem, NavState& s, int k, const Eigen::Quaterniond& attitude,
                                                const ins::ImuBias& bias, const Eigen::Vector3d& attitudeSigma,
                                                double gyroBiasSigma, double accelBiasSigma) {
  std::vector<FactorRecord> records(2);
  for (auto& r : records) {
    r.kind = FactorKind::StatePrior;
    r.epoch = k;
  }
  records[0].block = problem.AddResidualBlock(factors::AttitudePriorFactor::Create(attitude, attitudeSigma), nullptr, s.attitude);
  Eigen::Matrix<double, 6, 1> sigma;
  sigma << Eigen::Vector3d::Constant(gyroBiasSigma), Eigen::Vector3d::Constant(accelBiasSigma);
  records[1].block = problem.AddResidualBlock(
      new factors::PriorFactor(Eigen::VectorXd(bias), Eigen::MatrixXd(sigma.cwiseInverse().asDiagonal())), nullptr, s.bias);
  return records;
}

FactorRecord addAmbiguityPrior(ceres::Problem& problem, AmbiguityArc& arc, double sigmaCycles) {
  FactorRecord record;
  record.kind = FactorKind::AmbiguityPrior;
  record.epoch = arc.firstEpoch;
  record.sat = arc.sat;
  record.signal = arc.code;
  record.arc = arc.id;
  record.sigma = sigmaCycles;
  Eigen::VectorXd mean(1);
  mean << arc.value;
  Eigen::MatrixXd sqrtInformation(1, 1);
  sqrtInformation << 1.0 / sigmaCycles;
  record.block = problem.AddResidualBlock(new factors::PriorFactor(mean, sqrtInformation), nullptr, &arc.value);
  return record;
}

FactorResidual evaluateFactor(const ceres::Problem& problem, const FactorRecord& factor,
                              const ceres::LossFunction* loss) {
  double cost = 0;
  double residuals[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  problem.EvaluateResidualBlock(factor.block, false, &cost, residuals, nullptr);
  FactorResidual out;
  // Factors of several residuals report the norm of their whitened residual vector.
  const bool vector = factor.kind == FactorKind::Motion || factor.kind == FactorKind::Imu ||
                      factor.kind == FactorKind::BiasWalk || factor.kind == FactorKind::AttitudeWalk ||
                      factor.kind == FactorKind::StatePrior;
  out.normalized = vector ? std::sqrt(2.0 * cost) : residuals[0];
  out.residual = out.normalized * factor.sigma;
  if (loss) {
    double rho[3];
    loss->Evaluate(out.normalized * out.normalized, rho);
    out.weight = rho[1];
  }
  return out;
}

}  // namespace slipguard::graph
