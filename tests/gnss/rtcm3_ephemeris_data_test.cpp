// Every record of the shared data's navigation files (GPS, GLONASS, Galileo F/NAV and I/NAV,
// QZSS, BeiDou; RINEX 3 and 2) through the RTCM 3 ephemeris encoder and decoder
// (rtcm3_ephemeris.h): back within half of each field's scale factor, none left unsendable.
#include "gnss/ephemeris_compare.h"
#include "test_support.h"

#include "slipguard/gnss/rinex_nav.h"
#include "slipguard/gnss/rtcm3_ephemeris.h"

#include <gtest/gtest.h>

#include <type_traits>

namespace slipguard::gnss {
namespace {

struct Counts {
  std::size_t kepler = 0, glonass = 0, notSent = 0;
  double worst = 0.0;
};

Counts roundTripFile(const std::string& path) {
  const NavigationData nav = readRinexNav(path);
  NavigationData back;
  Counts n;
  std::string problem;
  // Each record decoded as if received at its own toe.
  const auto each = [&](const auto& records, auto& out, auto encode, auto decode) {
    for (const auto& e : records) {
      const auto m = encode(e, &problem);
      typename std::decay_t<decltype(out)>::value_type d;
      if (m.empty() || !decode(m, e.toe, d, problem)) {
        if (n.notSent++ < 3) ADD_FAILURE() << path << ": " << problem;
        continue;
      }
      out.push_back(d);
    }
  };
  each(nav.kepler, back.kepler, encodeRtcm3KeplerEphemeris, decodeRtcm3KeplerEphemeris);
  each(nav.glonass, back.glonass, encodeRtcm3GlonassEphemeris, decodeRtcm3GlonassEphemeris);
  const auto k = test::compareKepler(back.kepler, nav.kepler, test::EphemerisTolerance::AtResolution);
  const auto r = test::compareGlonass(back.glonass, nav.glonass, test::EphemerisTolerance::AtResolution);
  std::cout << test::describe(path + " Kepler", k) << test::describe(path + " GLONASS", r);
  EXPECT_EQ(k.compared, nav.kepler.size()) << path;
  EXPECT_EQ(r.compared, nav.glonass.size()) << path;
  EXPECT_EQ(k.fieldsOutside + r.fieldsOutside, 0u) << path;
  n.kepler = k.compared, n.glonass = r.compared, n.worst = std::max(k.worstRatio, r.worstRatio);
  return n;
}

TEST(Rtcm3EphemerisData, EveryRecordOfTheSharedNavFilesRoundTrips) {
  std::size_t files = 0;
  for (const char* name : {"nagoya_static/base.nav", "sept_3034/SEPT2650.21P", "cssrlib_078/SEPT078M.21P",
                           "geonet_0759_3040/07590920.05n"}) {
    const std::string path = test::sharedData(name);
    if (path.empty()) {
      std::cout << "shared data '" << name << "' not found; skipped\n";
      continue;
    }
    ++files;
    const Counts n = roundTripFile(path);
    std::cout << "[ measured ] " << name << ": " << n.kepler << " Kepler, " << n.glonass << " GLONASS records, "
              << n.notSent << " not sendable, worst |difference| / half a scale factor " << n.worst << "\n";
    EXPECT_EQ(n.notSent, 0u);
    EXPECT_LT(n.worst, 0.01);  // broadcast values: on the fields' grids but for RINEX's 12 digits
  }
  if (files == 0) GTEST_SKIP() << "no shared navigation file found under " << test::sharedDataDir();
}

}  // namespace
}  // namespace slipguard::gnss
