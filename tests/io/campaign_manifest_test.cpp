// The campaign manifest: which solve keys a session gets (defaults < its config file < its own
// keys), paths against the file that names them, output_dir dropped, and the errors a bad
// manifest gets (file, line, what is wrong).
#include "slipguard/io/campaign_manifest.h"

#include "slipguard/core/error.h"
#include "test_support.h"

#include <yaml-cpp/yaml.h>

#include <gtest/gtest.h>

#include <filesystem>

using namespace slipguard;

namespace {

std::string errorOf(const std::string& path) {
  try {
    io::readCampaignManifest(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CampaignManifest, DefaultsThenConfigThenSessionKeysWithPathsResolved) {
  const std::string dir = test::scratchDir();
  std::filesystem::create_directories(dir + "/cfg");
  test::writeFile(dir + "/cfg/day1.yaml", "rover: r1.obs\nbase: b1.obs\nnav: [n1.nav, n1b.nav]\nbase_position: header\n"
                                          "elevation_mask_deg: 10\nfrequencies: 1\noutput_dir: somewhere\n");
  test::writeFile(dir + "/m.yaml",
                  "defaults: {elevation_mask_deg: 15, systems: [G, E], base_position_llh: [35, 136, 50]}\n"
                  "slurm: {partition: short, time: \"00:10:00\", mem_per_task: 2G, cpus_per_task: 2}\n"
                  "sessions:\n"
                  "  - {name: day1, config: cfg/day1.yaml, frequencies: 2, truth: t/truth.csv}\n"
                  "  - {name: day2, rover: /abs/r2.obs, base: b2.obs, nav: n2.nav, truth_ecef: [1, 2, 3]}\n");
  const io::CampaignManifest m = io::readCampaignManifest(dir + "/m.yaml");
  ASSERT_EQ(m.sessions.size(), 2u);
  EXPECT_EQ(m.slurm.partition, "short");
  EXPECT_EQ(m.slurm.time, "00:10:00");
  EXPECT_EQ(m.slurm.memPerTask, "2G");
  EXPECT_EQ(m.slurm.cpusPerTask, 2);

  const YAML::Node a = YAML::Load(m.sessions[0].solveConfig);
  EXPECT_EQ(a["rover"].as<std::string>(), dir + "/cfg/r1.obs");   // relative to the config file
  EXPECT_EQ(a["nav"][1].as<std::string>(), dir + "/cfg/n1b.nav");
  EXPECT_EQ(a["elevation_mask_deg"].as<double>(), 10.0);          // the config over the defaults
  EXPECT_EQ(a["frequencies"].as<int>(), 2);                       // the session over its config
  EXPECT_EQ(a["systems"].size(), 2u);                             // from the defaults
  EXPECT_EQ(a["base_position"].as<std::string>(), "header");      // the config's way, not the defaults'
  EXPECT_FALSE(a["base_position_llh"]);
  EXPECT_FALSE(a["output_dir"]);                                  // the campaign places the outputs
  EXPECT_EQ(m.sessions[0].truthCsv, dir + "/t/truth.csv");        // relative to the manifest
  EXPECT_FALSE(m.sessions[0].truthEcef);

  const YAML::Node b = YAML::Load(m.sessions[1].solveConfig);
  EXPECT_EQ(b["rover"].as<std::string>(), "/abs/r2.obs");
  EXPECT_EQ(b["base"].as<std::string>(), dir + "/b2.obs");
  EXPECT_EQ(b["base_position_llh"].size(), 3u);
  EXPECT_EQ(b["elevation_mask_deg"].as<double>(), 15.0);
  ASSERT_TRUE(m.sessions[1].truthEcef);
  EXPECT_EQ(*m.sessions[1].truthEcef, Eigen::Vector3d(1, 2, 3));
  EXPECT_TRUE(m.sessions[1].truthCsv.empty());
}

TEST(CampaignManifest, BadManifestsNameFileLineAndProblem) {
  const std::string dir = test::scratchDir();
  auto check = [&](const std::string& text, const std::string& expected) {
    test::writeFile(dir + "/m.yaml", text);
    const std::string e = errorOf(dir + "/m.yaml");
    EXPECT_NE(e.find(expected), std::string::npos) << "got: " << e;
  };
  check("sessions: []\n", "m.yaml:1: 'sessions': expected a non-empty list");
  check("session:\n  - {name: a, rover: r.obs}\n", "m.yaml:1: unknown key 'session' (defaults, sessions, slurm)");
  check("sessions:\n  - {rover: r.obs}\n", "m.yaml:2: a session needs a 'name'");
  check("sessions:\n  - {name: a/b, rover: r.obs}\n", "session name 'a/b': use letters, digits");
  check("sessions:\n  - {name: .hidden, rover: r.obs}\n", "session name '.hidden'");
  check("sessions:\n  - {name: a, base: b.obs}\n", "session 'a': give a solve configuration (config: FILE) or its inputs");
  check("sessions:\n  - {name: a, rover: r.obs, elevation: 5}\n", "m.yaml:2: unknown key 'elevation' (not a solve configuration key)");
  check("sessions:\n  - {name: a, config: missing.yaml}\n", "missing.yaml: file not found");
  check("sessions:\n  - {name: a, rover: r.obs, truth: t.csv, truth_llh: [1, 2, 3]}\n", "give one of truth, truth_llh and truth_ecef");
  check("slurm: {queue: x}\nsessions:\n  - {name: a, rover: r.obs}\n", "m.yaml:1: 'slurm': unknown key 'queue'");
  check("sessions:\n  - {name: a, rover: r.obs}\n  - {name: a, rover: s.obs}\n", "m.yaml:3: session name 'a' given twice (also on line 2)");
}
