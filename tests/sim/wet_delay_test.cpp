// The residual zenith wet delay of each receiver (gnss.tropo_wet_sigma_m,
// tropo_wet_walk_m_per_sqrt_h): without the keys the simulation is the same to the byte (a random
// stream of its own, no draws); with them code and carrier of both receivers move by the same
// amount on every band (non-dispersive), and the smallest move of an epoch (the highest
// satellite, mapping ~1) walks with the configured step and is the zenith value of
// wet_delay_truth.csv times that mapping.
#include "sim_test_scenarios.h"
#include "test_support.h"

#include "slipguard/gnss/rinex_obs_reader.h"
#include "slipguard/io/csv.h"
#include "slipguard/sim/scenario.h"
#include "slipguard/sim/simulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>

namespace slipguard::sim {
namespace {

std::string body(const std::string& path) {
  const std::string text = slipguard::test::readFile(path);
  return text.substr(text.find("END OF HEADER"));
}

struct Moves {
  double worstDispersion = 0.0;  // m: |code - carrier| and |L1 - L2| of one satellite's move
  std::vector<double> smallest;  // m, per epoch: the move of the satellite that moved least
};

// Moves of the G/E/C code and carrier (m) from file a to file b, per epoch.
Moves movesBetween(const std::string& a, const std::string& b) {
  gnss::RinexObsReader ra(a), rb(b);
  gnss::ObservationEpoch ea, eb;
  Moves m;
  while (ra.next(ea) && rb.next(eb)) {
    double smallest = 1e9;
    for (const auto& s : ea.satellites) {
      const auto* t = eb.find(s.sat);
      if (!t || s.sat.systemChar() != 'G') continue;
      const char* carriers[] = {"1C", "2W"};
      const double lambda[] = {0.190293673, 0.244210213};
      double first = 0.0;
      for (int band = 0; band < 2; ++band) {
        const std::string c = std::string("C") + carriers[band], l = std::string("L") + carriers[band];
        if (!s.find(c) || !t->find(c) || !s.find(l) || !t->find(l)) continue;
        const double code = t->find(c)->value - s.find(c)->value;
        const double phase = (t->find(l)->value - s.find(l)->value) * lambda[band];
        m.worstDispersion = std::max(m.worstDispersion, std::abs(code - phase));
        if (band == 0) first = code;
        else m.worstDispersion = std::max(m.worstDispersion, std::abs(code - first));
      }
      if (std::abs(first) < std::abs(smallest)) smallest = first;
    }
    m.smallest.push_back(smallest);
  }
  return m;
}

TEST(WetDelay, BothReceiversMoveNonDispersivelyByAWalk) {
  const std::string dir = slipguard::test::scratchDir();
  const std::string plain = test::gnssDriveScenario(false, 120.0);
  runSimulation(parseScenario(plain, dir + "/a.yaml"), dir + "/plain");
  runSimulation(parseScenario(test::gnssDriveScenario(false, 120.0, "  tropo_wet_sigma_m: 0\n  tropo_wet_walk_m_per_sqrt_h: 0\n"),
                              dir + "/b.yaml"),
                dir + "/zero");
  // A walk of 0.6 m per sqrt(h): 1 cm per 1 s epoch, far above the files' 1 mm rounding.
  runSimulation(parseScenario(test::gnssDriveScenario(false, 120.0, "  tropo_wet_sigma_m: 0.05\n  tropo_wet_walk_m_per_sqrt_h: 0.6\n"),
                              dir + "/c.yaml"),
                dir + "/wet");
  EXPECT_TRUE(body(dir + "/plain/rover.obs") == body(dir + "/zero/rover.obs"));
  EXPECT_TRUE(body(dir + "/plain/base.obs") == body(dir + "/zero/base.obs"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/zero/wet_delay_truth.csv"));
  // wet_delay_truth.csv: each receiver's zenith value per epoch.
  std::map<std::string, std::vector<double>> zenith;
  {
    io::CsvReader csv(dir + "/wet/wet_delay_truth.csv");
    std::vector<std::string> f;
    while (csv.next(f)) {
      zenith["rover"].push_back(csv.number(f, csv.column("rover_zwd_m")));
      zenith["base"].push_back(csv.number(f, csv.column("base_zwd_m")));
    }
  }
  for (const char* receiver : {"rover", "base"}) {
    const Moves m = movesBetween(dir + "/plain/" + receiver + ".obs", dir + "/wet/" + receiver + ".obs");
    ASSERT_GT(m.smallest.size(), 100u);
    double sum = 0.0;
    for (std::size_t k = 1; k < m.smallest.size(); ++k) sum += std::pow(m.smallest[k] - m.smallest[k - 1], 2);
    const double step = std::sqrt(sum / static_cast<double>(m.smallest.size() - 1));
    std::cout << receiver << ": start " << 1e3 * m.smallest.front() << " mm at the highest GPS satellite, walk step "
              << 1e3 * step << " mm per epoch (configured 10), worst dispersion " << 1e3 * m.worstDispersion << " mm\n";
    EXPECT_LT(m.worstDispersion, 0.002);  // the files' rounding (1 mm code, 1e-3 cycle)
    // 10 mm x the highest satellite's mapping (1.0-1.1), plus the steps where another satellite
    // becomes the highest: measured 12.3 (rover) / 12.0 mm (base).
    EXPECT_NEAR(step, 0.0121, 0.0015);
    EXPECT_GT(std::abs(m.smallest.front()), 1e-3);
    // The highest GPS satellite's move is the zenith value times its mapping, 1 to 1/sin(55 deg),
    // to the files' rounding.
    ASSERT_EQ(zenith[receiver].size(), m.smallest.size());
    for (std::size_t k = 0; k < m.smallest.size(); ++k) {
      const double z = zenith[receiver][k], d = m.smallest[k];
      EXPECT_GE(d * z, 0.0) << receiver << " epoch " << k;
      EXPECT_GE(std::abs(d), std::abs(z) - 0.002) << receiver << " epoch " << k;
      EXPECT_LE(std::abs(d), 1.221 * std::abs(z) + 0.002) << receiver << " epoch " << k;
    }
  }
}

}  // namespace
}  // namespace slipguard::sim
