// Outage lengths before a carrier comes back, on hand-made epochs at 1 Hz.
#include "slipguard/gnss/carrier_outages.h"

#include <gtest/gtest.h>

using namespace slipguard;

namespace {
// G05 with L1C at every second but 4-5 (a 2 s outage) and 10-17 (8 s); L2W only from 12 on.
std::vector<gnss::ObservationEpoch> epochs() {
  std::vector<gnss::ObservationEpoch> out;
  for (int i = 0; i < 25; ++i) {
    gnss::ObservationEpoch e;
    e.time = GpsTime(1000 + i, 0.0);
    gnss::SatelliteObservation s{gnss::SatId::parse("G05"), {}};
    if (!(i >= 4 && i <= 5) && !(i >= 10 && i <= 17)) s.values["L1C"].value = 1e8 + i;
    if (i >= 12) s.values["L2W"].value = i == 20 ? 0.0 : 8e7 + i;  // 0.000: no phase
    e.satellites.push_back(s);
    out.push_back(e);
  }
  return out;
}
}  // namespace

TEST(CarrierOutages, GapLessOneIntervalBeforeEachReturn) {
  const gnss::CarrierOutages outages(epochs());
  EXPECT_DOUBLE_EQ(outages.interval(), 1.0);  // the median spacing
  EXPECT_DOUBLE_EQ(*outages.before("G05", "L1C", GpsTime(1006, 0.0)), 2.0);
  EXPECT_DOUBLE_EQ(*outages.before("G05", "L1C", GpsTime(1018, 0.0)), 8.0);
  EXPECT_DOUBLE_EQ(*outages.before("G05", "L1C", GpsTime(1003, 0.0)), 0.0);  // no outage
  EXPECT_DOUBLE_EQ(*outages.before("G05", "L2W", GpsTime(1021, 0.0)), 1.0);  // the 0.000 epoch is a gap
  EXPECT_FALSE(outages.before("G05", "L1C", GpsTime(1004, 0.0)));  // not there at that time
  EXPECT_FALSE(outages.before("G05", "L2W", GpsTime(1012, 0.0)));  // first seen: nothing before
  EXPECT_FALSE(outages.before("G07", "L1C", GpsTime(1006, 0.0)));
  const gnss::CarrierOutages at30s(epochs(), 30.0);  // a given interval wins over the median
  EXPECT_DOUBLE_EQ(*at30s.before("G05", "L1C", GpsTime(1018, 0.0)), 0.0);
}
