// gnss::KnownPositionCarrierTruth on real static data (nagoya_static, 0.99 m, surveyed points):
// every DD of every carrier signal both receivers track, over the whole session, sits within
// evaluate's 0.1 cycle of an integer, so --ambiguities-truth-from knows every DD there; a
// receiver point 10 cm off moves the DDs off their integers (the truth needs the right points).
// tests/sim/ambiguities_truth_test.cpp checks the integers themselves against a simulation's.
#include "test_support.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/frames.h"
#include "slipguard/gnss/ephemeris_store.h"
#include "slipguard/gnss/known_position_dd_truth.h"
#include "slipguard/gnss/rinex_nav.h"
#include "slipguard/gnss/rinex_obs_reader.h"

#include <cmath>
#include <iostream>
#include <map>

namespace slipguard::gnss {
namespace {

std::vector<ObservationEpoch> readObs(const std::string& path) {
  RinexObsReader reader(path);
  std::vector<ObservationEpoch> epochs;
  for (ObservationEpoch e; reader.next(e);) epochs.push_back(e);
  return epochs;
}

struct Fractions {
  std::size_t dds = 0, known = 0;
  double worst = 0.0;
  std::string worstDd;
};

// Every satellite's DD against the first one of its carrier code at the first epoch, whole session.
Fractions wholeSessionFractions(const KnownPositionCarrierTruth& truth, const std::vector<ObservationEpoch>& rover) {
  std::map<std::string, SatId> refOf;
  for (const auto& s : rover.front().satellites)
    for (const auto& [code, v] : s.values)
      if (code[0] == 'L' && s.sat.system != GnssSystem::Glonass && !refOf.count(code)) refOf[code] = s.sat;
  Fractions f;
  for (const auto& s : rover.front().satellites)
    for (const auto& [code, v] : s.values) {
      if (!refOf.count(code) || refOf.at(code) == s.sat) continue;
      const auto m = truth.ddMedian(s.sat, code, code, refOf.at(code), code, code, rover.front().time, rover.back().time);
      if (!m) continue;
      ++f.dds;
      const double fraction = std::abs(*m - std::round(*m));
      f.known += fraction < 0.1;
      if (fraction > f.worst) f.worst = fraction, f.worstDd = s.sat.toString() + "-" + refOf.at(code).toString() + " " + code;
    }
  return f;
}

TEST(KnownPositionDdTruth, NagoyaEveryDdOnAnInteger) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  const EphemerisStore store(readRinexNav(dir + "/base.nav"));
  const auto rover = readObs(dir + "/rover.obs"), base = readObs(dir + "/base.obs");
  const Eigen::Vector3d roverPoint =
      geodeticToEcef({35.13469901 * constants::kDegToRad, 136.97757549 * constants::kDegToRad, 104.8626});
  const Eigen::Vector3d basePoint =
      geodeticToEcef({35.134707705 * constants::kDegToRad, 136.977577939 * constants::kDegToRad, 104.853});
  const KnownPositionCarrierTruth truth(rover, base, store, roverPoint, basePoint);
  EXPECT_EQ(truth.epochs(), 301u);
  const Fractions f = wholeSessionFractions(truth, rover);
  std::cout << "nagoya: " << f.dds << " whole-session DDs, " << f.known << " within 0.1 cycle of an integer, worst "
            << f.worst << " (" << f.worstDd << ")\n";
  EXPECT_GT(f.dds, 50u);
  EXPECT_EQ(f.known, f.dds);
  // Measured worst 0.093 cycles (E21-E04 on E5b, L7Q); the other 116 closer: the 0.1-cycle test
  // is not far above what real multipath leaves on a 1 m baseline.
  EXPECT_LT(f.worst, 0.1);
  // The rover's point 10 cm east: the DDs leave their integers (measured: 15 of 117 stay within 0.1).
  const Eigen::Vector3d east = rotationEcefToEnu(35.13469901 * constants::kDegToRad, 136.97757549 * constants::kDegToRad)
                                   .transpose() *
                               Eigen::Vector3d(0.10, 0.0, 0.0);
  const Fractions off = wholeSessionFractions(KnownPositionCarrierTruth(rover, base, store, roverPoint + east, basePoint), rover);
  std::cout << "nagoya, rover point 10 cm east: " << off.known << " of " << off.dds << " within 0.1 cycle\n";
  EXPECT_LT(off.known, off.dds / 2);
}

}  // namespace
}  // namespace slipguard::gnss
