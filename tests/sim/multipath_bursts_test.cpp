// Urban multipath bursts at the rover (gnss.multipath.bursts_per_min, burst_s, burst_phase_m,
// burst_code_m): without them the simulation is the same to the byte (no random draws for them);
// with them (a random stream of their own) only the rover's code and carrier change, and the
// carrier's departures from the
// burst-free run come in stretches of about burst_s with about the configured size.
#include "sim_test_scenarios.h"
#include "test_support.h"

#include "slipguard/gnss/rinex_obs_reader.h"
#include "slipguard/sim/scenario.h"
#include "slipguard/sim/simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

namespace slipguard::sim {
namespace {

std::string withBursts(std::string yaml, const std::string& bursts) {
  const std::string key = "gnss:\n";
  const auto at = yaml.find(key);
  EXPECT_NE(at, std::string::npos);
  return yaml.insert(at + key.size(), "  multipath: {" + bursts + "}\n");
}

// The observations of a RINEX file (its header has the time the file was written).
std::string body(const std::string& path) {
  const std::string text = slipguard::test::readFile(path);
  return text.substr(text.find("END OF HEADER"));
}

TEST(MultipathBursts, OnlyTheRoverChangesInBurstsOfTheConfiguredSize) {
  const std::string dir = slipguard::test::scratchDir();
  const std::string plain = test::gnssDriveScenario(true, 300.0);
  runSimulation(parseScenario(plain, dir + "/a.yaml"), dir + "/plain");
  runSimulation(parseScenario(withBursts(plain, "bursts_per_min: 0"), dir + "/b.yaml"), dir + "/zero");
  runSimulation(parseScenario(withBursts(plain, "bursts_per_min: 2, burst_s: 3, burst_phase_m: 0.03, burst_code_m: 1.5"),
                              dir + "/c.yaml"),
                dir + "/bursts");
  EXPECT_TRUE(body(dir + "/plain/rover.obs") == body(dir + "/zero/rover.obs"));
  EXPECT_TRUE(body(dir + "/plain/base.obs") == body(dir + "/bursts/base.obs"));
  EXPECT_FALSE(body(dir + "/plain/rover.obs") == body(dir + "/bursts/rover.obs"));
  gnss::RinexObsReader a(dir + "/plain/rover.obs"), b(dir + "/bursts/rover.obs");
  gnss::ObservationEpoch ea, eb;
  double sum = 0;
  int n = 0, disturbed = 0, total = 0;
  while (a.next(ea) && b.next(eb)) {
    for (const auto& s : ea.satellites) {
      const auto* t = eb.find(s.sat);
      if (!t || !s.find("L1C") || !t->find("L1C")) continue;
      const double d = (t->find("L1C")->value - s.find("L1C")->value) * 0.1903;  // m
      ++total;
      if (std::abs(d) > 1e-3) {
        ++disturbed;
        sum += d * d;
        ++n;
      }
    }
  }
  const double rms = std::sqrt(sum / std::max(n, 1));
  const double share = static_cast<double>(disturbed) / total;
  std::cout << "L1 carrier: " << disturbed << " of " << total << " satellite-epochs in bursts (" << 100 * share
            << " %; 2 per minute of 3 s: 10 %), their error RMS " << 1e3 * rms << " mm (configured 30)\n";
  EXPECT_NEAR(share, 0.09, 0.02);  // measured 9.0 %
  EXPECT_NEAR(rms, 0.029, 0.005);  // measured 29.3 mm
}

}  // namespace
}  // namespace slipguard::sim
