#pragma once
// The campaign that the campaign tests run: four short real sessions of ../shared/data and three
// made by `slipguard simulate` from the repository's scenarios (shortened), optionally one whose
// rover file is cut off mid-epoch (a bad file), and the comparison of two campaigns' outputs.
#include "test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

namespace slipguard::test {

/// The sessions of the campaign, good ones first; "bad" last where asked for.
inline std::vector<std::string> campaignSessionNames(bool withBad) {
  std::vector<std::string> names{"nagoya", "geonet", "sept", "cssrlib", "sim_static", "sim_static_imu", "sim_drive"};
  if (withBad) names.push_back("bad");
  return names;
}

/// A scenario of data/ with its duration cut to `seconds`.
inline void writeShortScenario(const std::string& source, const std::string& from, const std::string& seconds,
                               const std::string& path) {
  std::string s = readFile(sourceDir() + "/data/" + source);
  s.replace(s.find(from), from.size(), "duration_s: " + seconds);
  writeFile(path, s);
}

/// Simulates the inputs into `dir` and writes `dir`/campaign.yaml (and campaign_good.yaml without
/// the bad session); returns "" or what failed. Needs the four shared data folders.
inline std::string writeCampaignInputs(const std::string& dir, const std::string& shared) {
  std::string log;
  writeShortScenario("sim_static.yaml", "duration_s: 600", "120", dir + "/static.yaml");
  writeShortScenario("sim_drive.yaml", "duration_s: 300", "60", dir + "/drive.yaml");
  for (const char* sim : {"static", "drive"})
    if (runCommand(slipguardBinary() + " simulate " + dir + "/" + sim + ".yaml -o " + dir + "/sim_" + sim, &log) != 0)
      return log;
  // The bad file: the simulated rover cut off inside its first epochs.
  const std::string rover = readFile(dir + "/sim_static/rover.obs");
  writeFile(dir + "/bad_rover.obs", rover.substr(0, 3000) + "cut off here\n");

  const std::string d = shared;
  std::string m =
      "defaults: {elevation_mask_deg: 15}\n"
      "slurm: {mem_per_task: 1000M, cpus_per_task: 1}\n"
      "sessions:\n"
      "  - {name: nagoya, rover: " + d + "/nagoya_static/rover.obs, base: " + d + "/nagoya_static/base.obs, nav: [" + d +
      "/nagoya_static/base.nav], base_position_llh: [35.134707705, 136.977577939, 104.853], truth_llh: [35.13469901, "
      "136.97757549, 104.8626]}\n"
      "  - {name: geonet, rover: " + d + "/geonet_0759_3040/07590920.05o, base: " + d + "/geonet_0759_3040/30400920.05o, nav: [" +
      d + "/geonet_0759_3040/07590920.05n], base_position_ecef: [-3978242.4348, 3382841.1715, 3649902.7667], systems: [G], "
      "truth_ecef: [-3976219.6636, 3382372.5411, 3652513.0541]}\n"
      "  - {name: sept, rover: " + d + "/sept_3034/SEPT265G.21O, base: " + d + "/sept_3034/3034265G.21O, nav: [" + d +
      "/sept_3034/SEPT2650.21P], base_position_ecef: [-3959400.631, 3385704.533, 3667523.111], systems: [G, E, J]}\n"
      "  - {name: cssrlib, rover: " + d + "/cssrlib_078/SEPT078M.21O, base: " + d + "/cssrlib_078/3034078M1.21O, nav: [" + d +
      "/cssrlib_078/SEPT078M.21P], base_position_ecef: [-3959400.631, 3385704.533, 3667523.111], truth_ecef: [-3962108.673, "
      "3381309.574, 3668678.638]}\n"
      // Relative paths: against the manifest's folder.
      "  - {name: sim_static, config: static_solve.yaml, truth: sim_static/truth.csv}\n"
      "  - {name: sim_static_imu, config: static_solve.yaml, imu: sim_static/imu.csv, cluster: sim_static/cluster.yaml, "
      "truth: sim_static/truth.csv}\n"
      "  - {name: sim_drive, rover: sim_drive/rover.obs, base: sim_drive/base.obs, nav: sim_drive/brdc.nav, "
      "base_position: header, systems: [G, E, C], truth: sim_drive/truth.csv}\n";
  writeFile(dir + "/static_solve.yaml", "rover: sim_static/rover.obs\nbase: sim_static/base.obs\nnav: sim_static/brdc.nav\n"
                                        "base_position: header\noutput_dir: ignored\n");
  writeFile(dir + "/campaign_good.yaml", m);
  writeFile(dir + "/campaign.yaml", m + "  - {name: bad, rover: bad_rover.obs, base: sim_static/base.obs, nav: "
                                        "sim_static/brdc.nav, base_position: header}\n");
  return "";
}

/// summary.json with its wall-clock figures masked (the one output that differs run to run).
inline std::string withoutTimings(const std::string& json) {
  static const std::regex timing("\"(seconds|read_s|build_s|solve_s|fixing_s|covariance_s|total_s)\": ?[-0-9.e+]+");
  return std::regex_replace(json, timing, "\"$1\": T");
}

/// campaign_summary.csv without its last column (solve_s, wall time).
inline std::string withoutTimeColumn(const std::string& csv) {
  static const std::regex last(",[^,\n]*\n");
  return std::regex_replace(csv, last, "\n");
}

/// Every output file of session `name` in campaign `a` is in `b` with the same bytes (summary.json
/// up to its timings); returns the number of files compared.
inline std::size_t expectSameSessionOutputs(const std::string& a, const std::string& b, const std::string& name) {
  std::size_t compared = 0;
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(a + "/" + name)) files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  for (const std::string& f : files) {
    const std::string x = readFile(a + "/" + name + "/" + f), y = readFile(b + "/" + name + "/" + f);
    if (f == "summary.json") EXPECT_EQ(withoutTimings(x), withoutTimings(y)) << name << "/" << f;
    else EXPECT_TRUE(x == y) << name << "/" << f << " differs between " << a << " and " << b;
    ++compared;
  }
  EXPECT_GE(compared, 6u) << name;  // solution.pos, states.csv, residuals.csv, ambiguities.csv, slips.csv, summary.json
  return compared;
}

}  // namespace slipguard::test
