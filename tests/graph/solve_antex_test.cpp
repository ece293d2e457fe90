// Antennas on real data: cssrlib_078 (JAVRINGANT_DM rover, its header's radome JVDM not in
// igs05 so NONE is used; the GEONET base's header leaves the antenna blank, the config names its
// TRM59800.00 SCIS) solved without and with `antex:` (igs05.atx: cssrlib_test.atx has neither
// JAVRINGANT_DM NONE nor TRM59800.00 SCIS), the height and horizontal error against the
// independent truth (SOURCE.txt) printed and asserted near what was measured; an antenna not in
// the file is a counted warning in summary.json.
#include "slipguard/core/frames.h"
#include "slipguard/gnss/antex.h"
#include "slipguard/io/truth_file.h"
#include "slipguard/sim/scenario.h"
#include "slipguard/sim/simulator.h"
#include "solve_test_support.h"

#include <gtest/gtest.h>

#include <cmath>

namespace slipguard {
namespace {

struct Errors {
  std::size_t epochs = 0, fixed = 0;
  double meanUp = 0, meanHorizontal = 0;  // m: mean up error; horizontal norm of the mean EN error
};

Errors errorsOf(const std::vector<io::PosRecord>& solution, const Eigen::Vector3d& truth) {
  Errors e;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& r : solution) {
    sum += ecefToEnu(r.ecef, truth);
    ++e.epochs;
    e.fixed += r.quality == 1;
  }
  if (e.epochs == 0) return e;
  sum /= static_cast<double>(e.epochs);
  e.meanUp = sum.z();
  e.meanHorizontal = std::hypot(sum.x(), sum.y());
  return e;
}

std::string cssrlibYaml(const std::string& dir, const std::string& antennaKeys) {
  return "rover: " + dir + "/SEPT078M.21O\nbase: " + dir + "/3034078M1.21O\nnav: [" + dir +
         "/SEPT078M.21P]\nbase_position_ecef: [-3959400.631, 3385704.533, 3667523.111]\nsystems: [G, E, C, J]\n"
         "frequencies: 2\n" + antennaKeys;
}

TEST(SolveAntex, Cssrlib078HeightWithAndWithoutPcoPcv) {
  SLIPGUARD_REQUIRE_SHARED(dir, "cssrlib_078");
  SLIPGUARD_REQUIRE_SHARED(antex, "antex/igs05.atx");
  const Eigen::Vector3d truth(-3962108.673, 3381309.574, 3668678.638);

  const io::SolveConfig without = test::solveYaml(cssrlibYaml(dir, ""), "without");
  const io::SolveConfig with =
      test::solveYaml(cssrlibYaml(dir, "antex: " + antex + "\nbase_antenna: \"TRM59800.00     SCIS\"\n"), "with");
  const Errors a = errorsOf(test::solutionOf(without), truth), b = errorsOf(test::solutionOf(with), truth);
  std::cout << "cssrlib_078 without antex: " << a.epochs << " epochs (" << a.fixed << " fixed), mean up error "
            << a.meanUp * 1e3 << " mm, mean horizontal " << a.meanHorizontal * 1e3 << " mm\n"
            << "cssrlib_078 with igs05.atx: " << b.epochs << " epochs (" << b.fixed << " fixed), mean up error "
            << b.meanUp * 1e3 << " mm, mean horizontal " << b.meanHorizontal * 1e3 << " mm\n";
  ASSERT_GT(a.epochs, 50u);
  EXPECT_EQ(a.epochs, b.epochs);
  EXPECT_EQ(a.fixed, a.epochs);
  EXPECT_EQ(b.fixed, b.epochs);
  // Measured (mm; README "Antennas"): up +0.33 without, -1.81 with; horizontal 1.73 / 2.12. The
  // correction lowers the rover by about the PCO difference (JAVRINGANT_DM's L1 up 89.31 mm vs
  // TRM59800.00 SCIS 86.60) plus PCV; that the truth agrees better without says the truth
  // (cssrlib's xyz_ref) was not made with these antenna models, not which is right.
  EXPECT_NEAR(a.meanUp * 1e3, 0.33, 0.3);
  EXPECT_NEAR(b.meanUp * 1e3, -1.81, 0.3);
  EXPECT_NEAR(a.meanHorizontal * 1e3, 1.73, 0.3);
  EXPECT_NEAR(b.meanHorizontal * 1e3, 2.12, 0.3);
  EXPECT_LT(b.meanUp, a.meanUp - 1e-3);

  // summary.json: both antennas found, the rover's radome fallback counted; nothing without.
  const std::string summary = test::summaryOf(with);
  std::cout << summary.substr(summary.find("\"antennas\"")) << "\n";
  EXPECT_NE(summary.find("\"rover\": \"JAVRINGANT_DM   JVDM\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"rover_used\": \"JAVRINGANT_DM NONE\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"base_used\": \"TRM59800.00 SCIS\""), std::string::npos) << summary;
  EXPECT_EQ(test::summaryNumber(summary, gnss::kWarnAntexRadomeFallback), 1.0);
  EXPECT_EQ(test::summaryNumber(summary, gnss::kWarnAntexAntennaMissing), -1.0);
  EXPECT_EQ(test::summaryOf(without).find("\"antennas\""), std::string::npos);
}

TEST(SolveAntex, AntennaMissingFromTheFileIsACountedWarning) {
  SLIPGUARD_REQUIRE_SHARED(dir, "cssrlib_078");
  SLIPGUARD_REQUIRE_SHARED(antex, "antex/cssrlib_test.atx");
  // cssrlib_test.atx has JAVRINGANT_DM SCIS only: the rover's JVDM has no NONE to fall back to;
  // the base's header is blank. Both ends missing: two warnings, the solve goes on uncorrected.
  const io::SolveConfig config = test::solveYaml(cssrlibYaml(dir, "antex: " + antex + "\n"), "missing");
  const std::string summary = test::summaryOf(config);
  EXPECT_EQ(test::summaryNumber(summary, gnss::kWarnAntexAntennaMissing), 2.0) << summary;
  EXPECT_NE(summary.find("\"rover_used\": \"\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"base_used\": \"\""), std::string::npos) << summary;
  EXPECT_GT(test::solutionOf(config).size(), 50u);
}

// An ANTEX 1.4 line: the record's content in columns 1-60, its label in 61-80.
std::string antexLine(const std::string& content, const std::string& label) {
  std::string l = content;
  l.resize(60, ' ');
  return l + label + "\n";
}

// A receiver antenna block with the same PCO (north, east, up; mm) on G01, G02, G05 and no PCV.
std::string antexAntenna(const std::string& type, const Eigen::Vector3d& pcoNeuMm) {
  std::string t = type;
  t.resize(16, ' ');
  std::string block = antexLine("", "START OF ANTENNA") + antexLine(t + "NONE", "TYPE / SERIAL NO") +
                      antexLine("     0.0", "DAZI") + antexLine("     0.0  90.0   5.0", "ZEN1 / ZEN2 / DZEN") +
                      antexLine("     3", "# OF FREQUENCIES");
  char pco[64];
  std::snprintf(pco, sizeof pco, "%10.2f%10.2f%10.2f", pcoNeuMm[0], pcoNeuMm[1], pcoNeuMm[2]);
  std::string noazi = "   NOAZI";
  for (int i = 0; i < 19; ++i) noazi += "    0.00";
  for (const char* f : {"G01", "G02", "G05"})
    block += antexLine(std::string("   ") + f, "START OF FREQUENCY") + antexLine(pco, "NORTH / EAST / UP") + noazi + "\n" +
             antexLine(std::string("   ") + f, "END OF FREQUENCY");
  return block + antexLine("", "END OF ANTENNA");
}

// The simulator's rover antenna with a 10 cm PCO up (the base's none): solved without antex the
// height is the phase centre's, 10 cm up; with an ANTEX file that has the PCO it comes back.
TEST(SolveAntex, SimulatedPcoIsRecovered) {
  const std::string sim = test::testSubfolder("sim");
  std::string scenario = test::readFile(std::string(SLIPGUARD_SOURCE_DIR) + "/data/sim_static.yaml");
  for (int i = 0; i < 2; ++i) scenario.replace(scenario.find("duration_s: 600"), 15, "duration_s: 120");
  scenario.replace(scenario.find("gnss:\n"), 6, "gnss:\n  rover_pco_enu_m: [0, 0, 0.10]\n");
  sim::runSimulation(sim::parseScenario(scenario, std::string(SLIPGUARD_SOURCE_DIR) + "/data/sim_static.yaml"), sim);
  const std::string antex = sim + "/sim.atx";
  test::writeFile(antex, antexLine("     1.4            M", "ANTEX VERSION / SYST") + antexLine("A", "PCV TYPE / REFANT") +
                             antexLine("", "END OF HEADER") + antexAntenna("SIMULATED", Eigen::Vector3d(0, 0, 100)) +
                             antexAntenna("SIMZERO", Eigen::Vector3d::Zero()));
  const auto truth = io::readTruthCsv(sim + "/truth.csv");
  auto meanUp = [&](const io::SolveConfig& config) {
    double sum = 0;
    std::size_t n = 0;
    for (const auto& r : test::solutionOf(config)) {
      Eigen::Vector3d p;
      if (!io::interpolateTruth(truth, r.time, p)) continue;
      sum += ecefToEnu(r.ecef, p).z();
      ++n;
    }
    EXPECT_GT(n, 100u);
    return n ? sum / static_cast<double>(n) : 0.0;
  };
  const std::string common = "rover: " + sim + "/rover.obs\nbase: " + sim + "/base.obs\nnav: [" + sim +
                             "/brdc.nav]\nbase_position: header\nsystems: [G, E, C]\n";
  const double without = meanUp(test::solveYaml(common, "without"));
  const io::SolveConfig withConfig = test::solveYaml(common + "antex: " + antex + "\nbase_antenna: SIMZERO\n", "with");
  const double with = meanUp(withConfig);
  std::cout << "simulated 10 cm PCO up: mean up error " << without * 1e3 << " mm without antex, " << with * 1e3
            << " mm with\n";
  EXPECT_NEAR(without, 0.10, 0.003);  // measured 100.04 mm and 0.04 mm
  EXPECT_NEAR(with, 0.0, 0.003);
  EXPECT_EQ(test::summaryNumber(test::summaryOf(withConfig), gnss::kWarnAntexAntennaMissing), -1.0);
}

}  // namespace
}  // namespace slipguard
