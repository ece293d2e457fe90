// AtmosphereStates: a satellite's ionosphere is one chain while it is observed (a random walk
// between consecutive epochs, a prior where the chain starts, again after a gap longer than the
// arcs' maximal one), the wet delay one chain over the session; a warm start takes the values of
// the same epochs; the walk's residual is the step over q sqrt(dt).
#include "slipguard/graph/atmosphere_states.h"

#include <gtest/gtest.h>

#include <cmath>

namespace slipguard::graph {
namespace {

gnss::SatId sat(int prn) { return gnss::SatId{gnss::GnssSystem::Gps, prn}; }

// A code and a carrier set of `sats` against G03 at t seconds.
SessionEpoch epochAt(double t, const std::vector<int>& sats) {
  SessionEpoch e;
  e.time = GpsTime::fromWeekSow(2320, 100.0 + t);
  for (const auto observable : {gnss::DdObservable::Code, gnss::DdObservable::Carrier, gnss::DdObservable::Doppler}) {
    gnss::DoubleDifferenceSet set;
    set.observable = observable;
    set.reference = sat(3);
    for (int prn : sats) set.sats.push_back(sat(prn));
    e.sets.push_back(set);
  }
  return e;
}

std::size_t countOf(const std::vector<FactorRecord>& records, int k, const std::string& what) {
  std::size_t n = 0;
  for (const auto& r : records)
    if (r.kind == FactorKind::Atmosphere && r.epoch == k && (what == "zwd" ? r.sat.prn == 0 : r.sat.prn != 0)) ++n;
  return n;
}

TEST(AtmosphereStates, ChainsPriorsAndWalks) {
  const AtmosphereModel model = chooseAtmosphere(IonosphereMode::Weighted, TroposphereMode::Estimate, 20.0, 0.0);
  // G01 throughout, G02 missing at t = 2 and back at 3 (a 2 s gap: a new chain with maxGap 1.5).
  const std::vector<SessionEpoch> epochs{epochAt(0, {1, 2}), epochAt(1, {1, 2}), epochAt(2, {1}), epochAt(3, {1, 2})};
  ceres::Problem problem;
  AtmosphereStates states(model, epochs.size(), 1.5, 0.6);
  std::vector<FactorRecord> records;
  for (int k = 0; k < 4; ++k) {
    const AtmosphereBlocks b = states.addEpoch(problem, epochs[static_cast<std::size_t>(k)], k, nullptr, records);
    ASSERT_TRUE(b.ionosphere);
    EXPECT_NE(b.ionosphere(sat(1)), nullptr);
    EXPECT_NE(b.ionosphere(sat(3)), nullptr);  // the reference has its own
    EXPECT_EQ(b.ionosphere(sat(4)), nullptr);
    EXPECT_EQ(b.wetZenith, states.wetZenith(k));
    EXPECT_DOUBLE_EQ(b.latitude, 0.6);
  }
  // Epoch 0: priors on G01, G02, G03 and the wet delay; 1: walks; 2: G01, G03 walk; 3: G02 prior.
  EXPECT_EQ(countOf(records, 0, "iono"), 3u);
  EXPECT_EQ(countOf(records, 0, "zwd"), 1u);
  EXPECT_NEAR(records.front().sigma, model.ionosphereSigma, 1e-15);
  EXPECT_EQ(countOf(records, 2, "iono"), 2u);
  EXPECT_EQ(countOf(records, 3, "iono"), 3u);
  std::size_t priors = 0;
  for (const auto& r : records)
    if (r.epoch == 3 && r.sat == sat(2)) priors += std::abs(r.sigma - model.ionosphereSigma) < 1e-15;
  EXPECT_EQ(priors, 1u);  // G02's new chain
  EXPECT_EQ(states.blocks(0).size(), 4u);
  EXPECT_EQ(states.blocks(2).size(), 3u);
  EXPECT_EQ(problem.NumResidualBlocks(), static_cast<int>(records.size()));

  // The walk of G01 from epoch 0 to 1: a 1 mm step is 1 mm / (q sqrt(1 s)) sigmas.
  *const_cast<double*>(states.ionosphere(1, sat(1))) = 0.001;
  for (const auto& r : records) {
    if (r.epoch != 1 || r.sat != sat(1)) continue;
    double cost = 0.0, residual = 0.0;
    problem.EvaluateResidualBlock(r.block, false, &cost, &residual, nullptr);
    EXPECT_NEAR(residual, 0.001 / model.ionosphereWalk, 1e-9);
    EXPECT_NEAR(r.sigma, model.ionosphereWalk, 1e-15);
  }

  // A warm start takes the same epoch's values.
  ceres::Problem again;
  AtmosphereStates warm(model, epochs.size(), 1.5, 0.6);
  std::vector<FactorRecord> more;
  for (int k = 0; k < 4; ++k) warm.addEpoch(again, epochs[static_cast<std::size_t>(k)], k, &states, more);
  EXPECT_DOUBLE_EQ(*warm.ionosphere(1, sat(1)), 0.001);
  EXPECT_EQ(warm.ionosphere(2, sat(2)), nullptr);
}

TEST(AtmosphereStates, NothingWhenOff) {
  const AtmosphereModel model = chooseAtmosphere(IonosphereMode::Off, TroposphereMode::Model, 20.0, 0.0);
  ceres::Problem problem;
  AtmosphereStates states(model, 1, 1.5, 0.6);
  EXPECT_FALSE(states.any());
  std::vector<FactorRecord> records;
  const AtmosphereBlocks b = states.addEpoch(problem, epochAt(0, {1, 2}), 0, nullptr, records);
  EXPECT_FALSE(b.ionosphere);
  EXPECT_EQ(b.wetZenith, nullptr);
  EXPECT_TRUE(records.empty());
  EXPECT_TRUE(states.blocks(0).empty());
}

}  // namespace
}  // namespace slipguard::graph
