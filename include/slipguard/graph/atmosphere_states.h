#pragma once
// The estimated atmosphere of a batch problem (graph/atmosphere_model.h says which): per epoch a
// single-differenced slant ionosphere per satellite (m at f_L1) and one relative zenith wet
// delay (m), each a parameter block of size 1 that the epoch's DD code and carrier factors
// carry (factors/dd_atmosphere_terms.h). A satellite's states form a chain while it is
// observed: a random walk between consecutive epochs, a prior at the start of each chain
// (a satellite missing longer than the arcs' maximal gap starts a new chain, its ionosphere
// free of the old); the wet delay is one chain over the session.
#include "slipguard/gnss/types.h"
#include "slipguard/graph/atmosphere_model.h"
#include "slipguard/graph/epoch_factors.h"
#include "slipguard/graph/session_observations.h"

#include <ceres/ceres.h>

#include <map>
#include <vector>

namespace slipguard::graph {

class AtmosphereStates {
 public:
  AtmosphereStates(const AtmosphereModel& model, std::size_t epochs, double maxGapSeconds, double latitude);

  bool any() const { return model_.ionosphere || model_.wetZenith; }
  const AtmosphereModel& model() const { return model_; }

  /// Creates epoch k's states (values from `warm`'s same epoch when given, else the previous
  /// epoch's, else 0), adds their priors and random walks from epoch k-1 to `problem`, appends
  /// their records to `records`, and returns the blocks for the epoch's DD factors. Epochs in
  /// increasing order, each once.
  AtmosphereBlocks addEpoch(ceres::Problem& problem, const SessionEpoch& epoch, int k, const AtmosphereStates* warm,
                            std::vector<FactorRecord>& records);
  /// Epoch k's parameter blocks (for the elimination order).
  std::vector<double*> blocks(int k);
  /// The ionosphere of `sat` at epoch k (nullptr: none), the wet delay (nullptr: not estimated).
  const double* ionosphere(int k, const gnss::SatId& sat) const;
  const double* wetZenith(int k) const;
  const std::map<gnss::SatId, double>& ionosphereAt(int k) const { return epochs_[static_cast<std::size_t>(k)].ionosphere; }

 private:
  struct Epoch {
    GpsTime time;
    bool present = false;
    std::map<gnss::SatId, double> ionosphere;  // node addresses are the parameter blocks
    double wetZenith = 0.0;
  };
  AtmosphereModel model_;
  std::vector<Epoch> epochs_;
  double maxGap_;
  double latitude_;
};

}  // namespace slipguard::graph
