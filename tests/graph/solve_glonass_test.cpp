// GLONASS (FDMA) as float ambiguities on nagoya_static (two Septentrio mosaic-X5, 0.99 m): the
// solution with and without GLONASS against the surveyed rover position, every epoch still fixed
// (from the other systems' integers), GLONASS carrier factors in residuals.csv with their
// normalised RMS, GLONASS arcs in ambiguities.csv and never fixed; L1 only; the window mode; a
// slip on a GLONASS carrier (a new float arc); a satellite whose channel is unknown (left out).
#include "solve_test_support.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/error.h"
#include "slipguard/core/frames.h"
#include "slipguard/io/csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

namespace slipguard::test {
namespace {

const Eigen::Vector3d kNagoyaRover = nagoyaRoverTruth();

// The DD factors of residuals.csv of one system: count and RMS of the normalised residual per
// kind, and the carrier signals.
struct SystemResiduals {
  std::map<std::string, std::size_t> count;
  std::map<std::string, double> rms;
  std::set<std::string> carrierSignals;
};

SystemResiduals residualsOf(const io::SolveConfig& config, char system) {
  io::CsvReader csv(config.outputDir + "/residuals.csv");
  const std::size_t kind = csv.column("factor"), sat = csv.column("sat"), ref = csv.column("ref_sat"),
                    signal = csv.column("signal"), normalized = csv.column("normalized");
  SystemResiduals out;
  std::vector<std::string> f;
  while (csv.next(f)) {
    if (f[sat].empty() || f[sat][0] != system || f[ref].empty()) continue;  // (the arcs' priors have no reference)
    EXPECT_EQ(f[ref][0], system) << "a DD against another system";
    const double z = csv.number(f, normalized);
    ++out.count[f[kind]];
    out.rms[f[kind]] += z * z;
    if (f[kind] == "carrier") out.carrierSignals.insert(f[signal]);
  }
  for (auto& [k, sum] : out.rms) sum = std::sqrt(sum / static_cast<double>(out.count[k]));
  return out;
}

// The GLONASS arcs of ambiguities.csv: how many, and how many carry a fixed integer or a DD in cycles.
struct GlonassArcs {
  std::size_t arcs = 0, fixed = 0, withCycles = 0, otherFixed = 0;
};

GlonassArcs glonassArcs(const io::SolveConfig& config) {
  io::CsvReader csv(config.outputDir + "/ambiguities.csv");
  const std::size_t sat = csv.column("sat"), fixed = csv.column("fixed_dd_cycles"), dd = csv.column("float_dd_cycles");
  GlonassArcs out;
  std::vector<std::string> f;
  while (csv.next(f)) {
    if (f[sat][0] != 'R') {
      out.otherFixed += !f[fixed].empty();
      continue;
    }
    ++out.arcs;
    out.fixed += !f[fixed].empty();
    out.withCycles += !f[dd].empty();
  }
  return out;
}

// GLONASS arcs float in ambiguities.csv, its factors in residuals.csv with normalised RMS near
// the measured ones (`carrier`, `code`, `doppler`), its carriers fitting like GPS's.
void expectGlonassFloat(const io::SolveConfig& config, std::size_t bands, double carrier, double code, double doppler) {
  const GlonassArcs arcs = glonassArcs(config);
  const SystemResiduals r = residualsOf(config, 'R'), gps = residualsOf(config, 'G');
  std::cout << "  GLONASS: " << arcs.arcs << " arcs (" << arcs.fixed << " fixed), carrier DDs " << r.count.at("carrier")
            << " (normalised rms " << r.rms.at("carrier") << "; GPS " << gps.rms.at("carrier") << "), code "
            << r.count.at("code") << " (" << r.rms.at("code") << "; GPS " << gps.rms.at("code") << "), doppler "
            << r.count.at("doppler") << " (" << r.rms.at("doppler") << "; GPS " << gps.rms.at("doppler") << ")\n";
  EXPECT_EQ(arcs.arcs, 7 * bands);  // R01 R03 R11 R12 R17 R18 R24 above the mask throughout
  EXPECT_EQ(arcs.fixed, 0u);
  EXPECT_EQ(arcs.withCycles, 0u);
  EXPECT_GT(arcs.otherFixed, 0u);
  EXPECT_EQ(r.carrierSignals.size(), bands);
  EXPECT_EQ(r.count.at("carrier"), r.count.at("code"));
  EXPECT_NEAR(r.rms.at("carrier"), carrier, 0.01);
  EXPECT_NEAR(r.rms.at("code"), code, 0.02);
  EXPECT_NEAR(r.rms.at("doppler"), doppler, 0.005);
  EXPECT_LT(r.rms.at("carrier"), 1.5 * gps.rms.at("carrier"));
  EXPECT_EQ(summaryNumber(summaryOf(config), "glonass_channel_unknown"), -1.0);  // every channel known
}

// Measured (2026-12-16): G+E+C+J L1+L2 h 1.25 / v 1.83 mm; with GLONASS h 1.11 / v 1.68 mm.
// GLONASS normalised residual RMS: carrier 0.20 (GPS 0.32), code 0.58 (GPS 0.50), Doppler 0.079.
TEST(SolveGlonass, NagoyaDualFrequencyWithAndWithoutGlonass) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  graph::SolveRunReport without, with;
  const auto a = scoreAgainstPoint(solutionOf(solveYaml(nagoyaYaml(dir, "[G, E, C, J]", 2), "gecj", &without)), kNagoyaRover);
  const auto config = solveYaml(nagoyaYaml(dir, "[G, R, E, C, J]", 2), "grecj", &with);
  const auto b = scoreAgainstPoint(solutionOf(config), kNagoyaRover);
  printScore("nagoya G+E+C+J L1+L2", a);
  printScore("nagoya G+R+E+C+J L1+L2", b);
  EXPECT_NEAR(a.horizontalRms, 0.00125, 0.00005);
  EXPECT_NEAR(a.verticalRms, 0.00183, 0.00005);
  EXPECT_EQ(b.epochs, 301u);
  EXPECT_DOUBLE_EQ(b.fixRate, 1.0);
  EXPECT_EQ(b.wrongFixRate, 0.0);
  EXPECT_TRUE(with.converged);
  EXPECT_EQ(with.fixedAmbiguities, with.ddAmbiguities);  // every non-GLONASS DD; GLONASS gives none
  EXPECT_EQ(with.ddAmbiguities, without.ddAmbiguities);
  EXPECT_GT(with.arcs, without.arcs);
  EXPECT_NEAR(b.horizontalRms, 0.00111, 0.00005);
  EXPECT_NEAR(b.verticalRms, 0.00168, 0.00005);
  expectGlonassFloat(config, 2, 0.203, 0.584, 0.079);
}

// Measured: G+E+C+J L1 h 1.40 / v 1.91 mm; with GLONASS h 1.37 / v 1.94 mm.
// GLONASS normalised residual RMS: carrier 0.19 (GPS 0.19), code 0.69 (GPS 0.34: GLONASS's C/A
// code has half GPS's chip rate), Doppler 0.056.
TEST(SolveGlonass, NagoyaL1OnlyWithGlonass) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  graph::SolveRunReport with;
  const auto a = scoreAgainstPoint(solutionOf(solveYaml(nagoyaYaml(dir, "[G, E, C, J]", 1), "gecj1")), kNagoyaRover);
  const auto config = solveYaml(nagoyaYaml(dir, "[G, R, E, C, J]", 1), "grecj1", &with);
  const auto b = scoreAgainstPoint(solutionOf(config), kNagoyaRover);
  printScore("nagoya G+E+C+J L1", a);
  printScore("nagoya G+R+E+C+J L1", b);
  EXPECT_DOUBLE_EQ(a.fixRate, 1.0);
  EXPECT_NEAR(a.horizontalRms, 0.00140, 0.00005);
  EXPECT_NEAR(a.verticalRms, 0.00191, 0.00005);
  EXPECT_EQ(b.epochs, 301u);
  EXPECT_DOUBLE_EQ(b.fixRate, 1.0);
  EXPECT_EQ(b.wrongFixRate, 0.0);
  EXPECT_EQ(with.fixedAmbiguities, with.ddAmbiguities);
  EXPECT_NEAR(b.horizontalRms, 0.00137, 0.00005);
  EXPECT_NEAR(b.verticalRms, 0.00194, 0.00005);
  expectGlonassFloat(config, 1, 0.194, 0.693, 0.056);
}

// The window mode (real-time: each epoch with the ephemerides broadcast by then). Measured: head
// h 1.26 / v 1.80 mm (without GLONASS 1.3 / 1.9 mm, window_smoother_test).
TEST(SolveGlonass, NagoyaWindowWithGlonass) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  const auto config = solveYaml(nagoyaYaml(dir, "[G, R, E, C, J]", 2) + "mode: window\n", "window");
  const auto head = scoreAgainstPoint(solutionOf(config), kNagoyaRover);
  printScore("nagoya window G+R+E+C+J L1+L2 head", head);
  EXPECT_EQ(head.epochs, 301u);
  EXPECT_DOUBLE_EQ(head.fixRate, 1.0);
  EXPECT_EQ(head.wrongFixRate, 0.0);
  EXPECT_NEAR(head.horizontalRms, 0.00126, 0.00005);
  EXPECT_NEAR(head.verticalRms, 0.00180, 0.00005);
  const GlonassArcs arcs = glonassArcs(config);
  EXPECT_EQ(arcs.arcs, 14u);
  EXPECT_EQ(arcs.fixed, 0u);
  EXPECT_EQ(arcs.withCycles, 0u);
}

// A slip of 3 cycles on R11's L1C at epoch 150 (injected into a copy of the rover file): the
// geometry-free screen flags both of R11's bands; each starts a new float arc, no integer repair
// is attempted (slips.csv: new_arc, no jump), and every epoch stays fixed.
TEST(SolveGlonass, SlipOnAGlonassCarrierStartsANewFloatArc) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  const std::string scratch = testSubfolder("input");
  std::string log;
  ASSERT_EQ(runCommand(slipguardBinary() + " inject-slips " + dir + "/rover.obs " + scratch + "/rover.obs --slips @150:R11:L1C:3 " +
                           "--truth-out " + scratch + "/slips_truth.csv",
                       &log),
            0)
      << log;
  std::string yaml = nagoyaYaml(dir, "[G, R, E, C, J]", 2);
  yaml.replace(yaml.find(dir + "/rover.obs"), dir.size() + 10, scratch + "/rover.obs");
  const auto config = solveYaml(yaml, "solve");
  const auto s = scoreAgainstPoint(solutionOf(config), kNagoyaRover);
  printScore("nagoya G+R+E+C+J L1+L2, R11 L1C slipped", s);
  EXPECT_DOUBLE_EQ(s.fixRate, 1.0);
  EXPECT_EQ(s.wrongFixRate, 0.0);
  io::CsvReader csv(config.outputDir + "/slips.csv");
  const std::size_t sat = csv.column("sat"), status = csv.column("status"), jump = csv.column("float_jump_cycles"),
                    repaired = csv.column("repaired_cycles");
  std::vector<std::string> f;
  std::size_t r11 = 0;
  while (csv.next(f)) {
    if (f[sat][0] != 'R') continue;
    EXPECT_EQ(f[sat], "R11");
    EXPECT_EQ(f[status], "new_arc");
    EXPECT_EQ(f[jump], "");  // never estimated as an integer jump
    EXPECT_EQ(f[repaired], "");
    ++r11;
  }
  EXPECT_EQ(r11, 2u);  // L1C and L2C
  const GlonassArcs arcs = glonassArcs(config);
  EXPECT_EQ(arcs.arcs, 16u);
  EXPECT_EQ(arcs.fixed, 0u);
}

// Bad input: the rover header gives R01 channel 2 where the navigation file says 1. Its wavelength
// is then unknown: R01 is left out at every epoch with a counted warning, the rest solves as before.
TEST(SolveGlonass, ConflictingChannelLeavesTheSatelliteOutWithACountedWarning) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  const std::string scratch = testSubfolder("input");
  std::string rover = readFile(dir + "/rover.obs");
  const std::string slots = "  8 R01  1 R02 -4";
  const auto at = rover.find(slots);
  ASSERT_NE(at, std::string::npos);
  rover.replace(at, slots.size(), "  8 R01  2 R02 -4");
  writeFile(scratch + "/rover.obs", rover);
  std::string yaml = nagoyaYaml(dir, "[G, R, E, C, J]", 2);
  yaml.replace(yaml.find(dir + "/rover.obs"), dir.size() + 10, scratch + "/rover.obs");
  const auto config = solveYaml(yaml, "solve");
  const auto s = scoreAgainstPoint(solutionOf(config), kNagoyaRover);
  printScore("nagoya G+R+E+C+J L1+L2 without R01", s);
  EXPECT_EQ(summaryNumber(summaryOf(config), "glonass_channel_unknown"), 301.0);
  EXPECT_EQ(glonassArcs(config).arcs, 12u);  // six satellites, two bands
  io::CsvReader csv(config.outputDir + "/residuals.csv");
  const std::size_t sat = csv.column("sat"), ref = csv.column("ref_sat");
  std::vector<std::string> f;
  std::size_t r01 = 0;
  while (csv.next(f)) r01 += f[sat] == "R01" || f[ref] == "R01";
  EXPECT_EQ(r01, 0u);
  EXPECT_EQ(s.epochs, 301u);
  EXPECT_DOUBLE_EQ(s.fixRate, 1.0);
}

// Bad input: GLONASS alone (its ambiguities never fix, and the SPP that starts the states has
// no system left) stops with a message that says so, not with a misleading one about ephemerides.
TEST(SolveGlonass, GlonassAloneIsAClearError) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  try {
    solveYaml(nagoyaYaml(dir, "[R]", 2), "alone");
    FAIL() << "solved with GLONASS alone";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("GLONASS alone is not supported"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("solve.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace slipguard::test
