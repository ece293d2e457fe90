// Bad input to the smoother: each gets a clear error naming the file and what is wrong, before
// anything is written; a solve that does not converge says so and claims no fix.
#include "solve_test_support.h"

#include "slipguard/core/error.h"
#include "slipguard/gnss/rinex_obs_reader.h"
#include "slipguard/gnss/rinex_obs_writer.h"

#include <fstream>
#include <functional>

namespace slipguard::test {
namespace {

// The message of the slipguard::Error that solving `yaml` throws ("" if none); the output
// folder must not have been created.
std::string solveError(const std::string& yaml, std::string dir = "") {
  if (dir.empty()) dir = scratchDir();
  writeFile(dir + "/solve.yaml", yaml + "output_dir: out\n");
  try {
    const io::SolveConfig config = io::readSolveConfig(dir + "/solve.yaml");
    WarningLog warnings;
    warnings.setSink(nullptr);
    graph::runSolve(config, warnings);
  } catch (const Error& e) {
    EXPECT_FALSE(std::filesystem::exists(dir + "/out")) << "output written before the error: " << e.what();
    return e.what();
  }
  return "";
}

// Copies a RINEX observation file keeping only the satellites for which `keep` is true (the
// header's observation types of the other systems are dropped too).
void keepSatellites(const std::string& in, const std::string& out, const std::string& systems,
                    const std::function<bool(const gnss::SatId&)>& keep) {
  gnss::RinexObsReader reader(in);
  gnss::ObservationHeader header = reader.header();
  for (auto it = header.types.begin(); it != header.types.end();)
    it = systems.find(it->first) == std::string::npos ? header.types.erase(it) : std::next(it);
  gnss::RinexObsWriter writer(out, header);
  gnss::ObservationEpoch epoch;
  while (reader.next(epoch)) {
    std::vector<gnss::SatelliteObservation> kept;
    for (const auto& s : epoch.satellites)
      if (systems.find(s.sat.systemChar()) != std::string::npos && keep(s.sat)) kept.push_back(s);
    epoch.satellites = kept;
    writer.write(epoch);
  }
  writer.close();
}

TEST(SolveBadInput, NoCommonEpoch) {
  SLIPGUARD_REQUIRE_SHARED(nagoya, "nagoya_static");
  SLIPGUARD_REQUIRE_SHARED(geonet, "geonet_0759_3040");
  const std::string e = solveError("rover: " + nagoya + "/rover.obs\nbase: " + geonet + "/30400920.05o\nnav: " + nagoya +
                                   "/base.nav\nbase_position_ecef: [-3978242.4348, 3382841.1715, 3649902.7667]\n");
  EXPECT_NE(e.find("no epoch in common"), std::string::npos) << e;
  EXPECT_NE(e.find("rover.obs"), std::string::npos) << e;
}

TEST(SolveBadInput, NoCommonSatellite) {
  SLIPGUARD_REQUIRE_SHARED(nagoya, "nagoya_static");
  const std::string dir = scratchDir();
  const auto all = [](const gnss::SatId&) { return true; };
  // Different systems: no signal in common at all.
  keepSatellites(nagoya + "/rover.obs", dir + "/rover_gps.obs", "G", all);
  keepSatellites(nagoya + "/base.obs", dir + "/base_gal.obs", "E", all);
  const std::string nav = "\nnav: " + nagoya + "/base.nav\nbase_position_llh: [35.134707705, 136.977577939, 104.853]\n";
  const std::string e = solveError("rover: " + dir + "/rover_gps.obs\nbase: " + dir + "/base_gal.obs" + nav, dir);
  EXPECT_NE(e.find("no carrier phase in common"), std::string::npos) << e;
  // The same system and signals in both headers, but the rover has the even PRNs, the base the odd.
  keepSatellites(nagoya + "/rover.obs", dir + "/rover_even.obs", "G", [](const gnss::SatId& s) { return s.prn % 2 == 0; });
  keepSatellites(nagoya + "/base.obs", dir + "/base_odd.obs", "G", [](const gnss::SatId& s) { return s.prn % 2 == 1; });
  const std::string e2 =
      solveError("rover: " + dir + "/rover_even.obs\nbase: " + dir + "/base_odd.obs\nsystems: [G]" + nav, dir);
  EXPECT_NE(e2.find("no satellite in common"), std::string::npos) << e2;
  EXPECT_NE(e2.find("rover_even.obs"), std::string::npos) << e2;
}

TEST(SolveBadInput, NoEphemerisForTheSession) {
  SLIPGUARD_REQUIRE_SHARED(nagoya, "nagoya_static");
  SLIPGUARD_REQUIRE_SHARED(geonet, "geonet_0759_3040");
  const std::string e = solveError("rover: " + nagoya + "/rover.obs\nbase: " + nagoya + "/base.obs\nnav: " + geonet +
                                   "/07590920.05n\nbase_position_llh: [35.134707705, 136.977577939, 104.853]\n");
  EXPECT_NE(e.find("no broadcast ephemeris is valid"), std::string::npos) << e;
  EXPECT_NE(e.find("07590920.05n"), std::string::npos) << e;
}

TEST(SolveBadInput, BasePositionNotOnTheEarth) {
  SLIPGUARD_REQUIRE_SHARED(nagoya, "nagoya_static");
  const std::string files = "rover: " + nagoya + "/rover.obs\nbase: " + nagoya + "/base.obs\nnav: " + nagoya + "/base.nav\n";
  const std::string e = solveError(files + "base_position_ecef: [1000.0, 0.0, 0.0]\n");
  EXPECT_NE(e.find("not on the Earth"), std::string::npos) << e;
  EXPECT_NE(e.find("solve.yaml"), std::string::npos) << e;
}

TEST(SolveBadInput, MissingFileAndUnknownKey) {
  SLIPGUARD_REQUIRE_SHARED(nagoya, "nagoya_static");
  const std::string files =
      "rover: " + nagoya + "/rover.obs\nbase: " + nagoya + "/base.obs\nbase_position_llh: [35.134707705, 136.977577939, 104.853]\n";
  EXPECT_NE(solveError(files + "nav: " + nagoya + "/missing.nav\n").find("file not found"), std::string::npos);
  EXPECT_NE(solveError(files + "nav: " + nagoya + "/base.nav\nelevation_mask: 10\n").find("unknown key 'elevation_mask'"),
            std::string::npos);
  EXPECT_NE(solveError(files + "nav: " + nagoya + "/base.nav\nmode: sliding\n").find("expected batch or window"),
            std::string::npos);
}

TEST(SolveBadInput, NonConvergenceIsReportedAndClaimsNoFix) {
  SLIPGUARD_REQUIRE_SHARED(nagoya, "nagoya_static");
  graph::SolveRunReport report;
  const auto config = solveYaml(
      "rover: " + nagoya + "/rover.obs\nbase: " + nagoya + "/base.obs\nnav: " + nagoya +
          "/base.nav\nbase_position_llh: [35.134707705, 136.977577939, 104.853]\nsystems: [G]\nmax_iterations: 1\n",
      "one_iteration", &report);
  EXPECT_FALSE(report.converged);
  EXPECT_EQ(report.fixedEpochs, 0u);
  const std::string summary = readFile(config.outputDir + "/summary.json");
  EXPECT_NE(summary.find("\"converged\": false"), std::string::npos);
  for (const auto& r : solutionOf(config)) EXPECT_NE(r.quality, 1);
}

}  // namespace
}  // namespace slipguard::test
