#include "slipguard/graph/atmosphere_states.h"

#include "factors/prior_factor.h"
#include "factors/scalar_random_walk_factor.h"

namespace slipguard::graph {
namespace {

FactorRecord atmosphereRecord(int k, const gnss::SatId& sat, double sigma, ceres::ResidualBlockId block) {
  FactorRecord r;
  r.kind = FactorKind::Atmosphere;
  r.epoch = k;
  r.sat = sat;
  r.sigma = sigma;
  r.block = block;
  return r;
}

ceres::ResidualBlockId addPrior(ceres::Problem& problem, double* block, double sigma) {
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(1);
  Eigen::MatrixXd sqrtInformation(1, 1);
  sqrtInformation << 1.0 / sigma;
  return problem.AddResidualBlock(new factors::PriorFactor(mean, sqrtInformation), nullptr, block);
}

}  // namespace

AtmosphereStates::AtmosphereStates(const AtmosphereModel& model, std::size_t epochs, double maxGapSeconds, double latitude)
    : model_(model), epochs_(epochs), maxGap_(maxGapSeconds), latitude_(latitude) {}

AtmosphereBlocks AtmosphereStates::addEpoch(ceres::Problem& problem, const SessionEpoch& epoch, int k,
                                            const AtmosphereStates* warm, std::vector<FactorRecord>& records) {
  AtmosphereBlocks out;
  out.latitude = latitude_;
  Epoch& e = epochs_[static_cast<std::size_t>(k)];
  e.time = epoch.time;
  e.present = true;
  Epoch* before = k > 0 && epochs_[static_cast<std::size_t>(k - 1)].present ? &epochs_[static_cast<std::size_t>(k - 1)] : nullptr;
  const double dt = before ? epoch.time - before->time : 0.0;
  const Epoch* same = warm && static_cast<std::size_t>(k) < warm->epochs_.size() ? &warm->epochs_[static_cast<std::size_t>(k)] : nullptr;
  if (model_.ionosphere) {
    for (const auto& set : epoch.sets) {
      if (set.observable == gnss::DdObservable::Doppler) continue;
      for (const gnss::SatId& sat : set.sats) e.ionosphere.emplace(sat, 0.0);
      e.ionosphere.emplace(set.reference, 0.0);
    }
    for (auto& [sat, value] : e.ionosphere) {
      double* previous = nullptr;
      if (before && dt > 0.0 && dt <= maxGap_) {
        const auto it = before->ionosphere.find(sat);
        if (it != before->ionosphere.end()) previous = &it->second;
      }
      if (same && same->ionosphere.count(sat)) value = same->ionosphere.at(sat);
      else if (previous) value = *previous;
      if (previous) {
        auto* walk = new factors::ScalarRandomWalkFactor(dt, model_.ionosphereWalk);
        const double sigma = walk->sigma();
        records.push_back(atmosphereRecord(k, sat, sigma, problem.AddResidualBlock(walk, nullptr, previous, &value)));
      } else {
        records.push_back(atmosphereRecord(k, sat, model_.ionosphereSigma, addPrior(problem, &value, model_.ionosphereSigma)));
      }
    }
    out.ionosphere = [&e](const gnss::SatId& sat) -> double* {
      const auto it = e.ionosphere.find(sat);
      return it == e.ionosphere.end() ? nullptr : &it->second;
    };
  }
  if (model_.wetZenith) {
    e.wetZenith = same ? same->wetZenith : before ? before->wetZenith : 0.0;
    if (before && dt > 0.0) {
      auto* walk = new factors::ScalarRandomWalkFactor(dt, model_.wetZenithWalk);
      const double sigma = walk->sigma();
      records.push_back(atmosphereRecord(k, {}, sigma,
                                         problem.AddResidualBlock(walk, nullptr, &before->wetZenith, &e.wetZenith)));
    } else {
      records.push_back(atmosphereRecord(k, {}, model_.wetZenithSigma, addPrior(problem, &e.wetZenith, model_.wetZenithSigma)));
    }
    out.wetZenith = &e.wetZenith;
  }
  return out;
}

std::vector<double*> AtmosphereStates::blocks(int k) {
  std::vector<double*> out;
  Epoch& e = epochs_[static_cast<std::size_t>(k)];
  if (!e.present) return out;
  for (auto& [sat, value] : e.ionosphere) out.push_back(&value);
  if (model_.wetZenith) out.push_back(&e.wetZenith);
  return out;
}

const double* AtmosphereStates::ionosphere(int k, const gnss::SatId& sat) const {
  const Epoch& e = epochs_[static_cast<std::size_t>(k)];
  const auto it = e.ionosphere.find(sat);
  return it == e.ionosphere.end() ? nullptr : &it->second;
}

const double* AtmosphereStates::wetZenith(int k) const {
  const Epoch& e = epochs_[static_cast<std::size_t>(k)];
  return model_.wetZenith && e.present ? &e.wetZenith : nullptr;
}

}  // namespace slipguard::graph
