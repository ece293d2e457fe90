// The base's observations interpolated between two of its epochs (gnss/base_interpolation.h)
// against what it really recorded in between: nagoya_static's base, epochs k - 15 and k + 15
// giving k, for every k that has both. In double differences (one satellite against another of
// its system, the base clock common to both cancelling) the interpolated carrier must agree with
// the recorded one to what the base's own multipath does between its epochs, and the code to its
// noise. Measured (GPS L1, satellites without a loss of lock in the gap): carrier 2.3 mm RMS over
// a 2 s gap, 5.0 mm over 10 s, 15.7 mm over 30 s (worst 79 mm), growing with the gap as a random
// walk does, not as its square (a geometry error would); code 0.37 m.
#include "test_support.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/frames.h"
#include "slipguard/gnss/base_interpolation.h"
#include "slipguard/gnss/ephemeris_store.h"
#include "slipguard/gnss/rinex_nav.h"
#include "slipguard/gnss/rinex_obs_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

namespace slipguard::gnss {
namespace {

TEST(BaseInterpolation, ThirtySecondGapAgreesWithTheRecordedEpochInDoubleDifferences) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  const EphemerisStore store(readRinexNav(dir + "/base.nav"));
  const Eigen::Vector3d base = geodeticToEcef({35.134707705 * constants::kDegToRad, 136.977577939 * constants::kDegToRad, 104.853});
  RinexObsReader reader(dir + "/base.obs");
  std::vector<ObservationEpoch> epochs;
  ObservationEpoch e;
  while (reader.next(e)) epochs.push_back(e);
  ASSERT_GT(epochs.size(), 100u);
  const int half = 15;
  double carrierSum = 0, codeSum = 0, carrierWorst = 0;
  int carriers = 0, codes = 0;
  for (std::size_t k = half; k + half < epochs.size(); k += 10) {
    const ObservationEpoch made = interpolateBaseEpoch(epochs[k - half], epochs[k + half], epochs[k].time, base, store);
    // Against the first GPS satellite of the epoch (L1C, C1C): DD recorded minus interpolated.
    const SatelliteObservation* ref = nullptr;
    for (const auto& s : made.satellites)
      if (s.sat.system == GnssSystem::Gps && s.find("L1C") && s.find("C1C") && epochs[k].find(s.sat)) {
        ref = &s;
        break;
      }
    ASSERT_NE(ref, nullptr);
    const SatelliteObservation* refTrue = epochs[k].find(ref->sat);
    // An LLI on L1C at an epoch the interpolation skips over.
    const auto slipBetween = [&](const SatId& sat) {
      for (std::size_t j = k - half + 1; j <= k + half; ++j) {
        const SatelliteObservation* o = epochs[j].find(sat);
        if (!o || !o->find("L1C") || (o->find("L1C")->lli & 1)) return true;
      }
      return false;
    };
    const double lambda = constants::kSpeedOfLight / carrierFrequency(GnssSystem::Gps, "L1C");
    for (const auto& s : made.satellites) {
      if (s.sat.system != GnssSystem::Gps || s.sat == ref->sat) continue;
      const SatelliteObservation* t = epochs[k].find(s.sat);
      if (!t || !s.find("L1C") || !t->find("L1C") || !s.find("C1C") || !t->find("C1C")) continue;
      if (slipBetween(s.sat) || slipBetween(ref->sat)) continue;  // a base logging at 30 s would flag it at k + 15
      if (!refTrue->find("L1C") || !refTrue->find("C1C")) continue;
      const double ddCarrier = lambda * ((t->find("L1C")->value - refTrue->find("L1C")->value) -
                                         (s.find("L1C")->value - ref->find("L1C")->value));
      const double ddCode = (t->find("C1C")->value - refTrue->find("C1C")->value) - (s.find("C1C")->value - ref->find("C1C")->value);
      carrierSum += ddCarrier * ddCarrier;
      codeSum += ddCode * ddCode;
      carrierWorst = std::max(carrierWorst, std::abs(ddCarrier));
      ++carriers, ++codes;
    }
  }
  const double carrierRms = std::sqrt(carrierSum / carriers), codeRms = std::sqrt(codeSum / codes);
  std::cout << carriers << " GPS L1 DDs, 30 s gap: carrier recorded - interpolated RMS " << 1e3 * carrierRms << " mm (worst "
            << 1e3 * carrierWorst << " mm), code " << codeRms << " m\n";
  ASSERT_GT(carriers, 50);
  EXPECT_LT(carrierRms, 0.018);  // measured 15.7 mm (2 s: 2.3, 10 s: 5.0: the base's own multipath between its epochs)
  EXPECT_LT(codeRms, 0.45);  // measured 0.37 m
}

}  // namespace
}  // namespace slipguard::gnss
