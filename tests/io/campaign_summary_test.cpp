// The campaign summary's rows from a session's outputs: epochs and fixed from solution.pos (IMU-only
// Q 7 left out), slip decisions from slips.csv, RMS against the manifest's truth; a session whose
// outputs do not read back is "unscored", a failed one has no figures.
#include "slipguard/io/campaign_summary.h"

#include "slipguard/core/frames.h"
#include "slipguard/io/campaign_task_state.h"
#include "slipguard/io/pos_file.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

using namespace slipguard;

TEST(CampaignSummary, RowsFromTheSessionsOutputs) {
  const std::string dir = test::scratchDir();
  const Eigen::Vector3d truth(-3978242.4348, 3382841.1715, 3649902.7667);
  io::CampaignManifest m;
  m.path = dir + "/m.yaml";
  for (const char* name : {"good", "broken", "failed", "waiting"}) m.sessions.push_back({name, "rover: /r.obs\n", "", truth});
  const io::CampaignPlan plan = io::writeCampaignPlan(m, dir + "/c");

  // good: 4 epochs 3 cm east and 4 cm up of the truth (Q 1, 1, 2, 7); 2 repairs, 1 new arc.
  const Geodetic g = ecefToGeodetic(truth);
  const Eigen::Vector3d off = rotationEcefToEnu(g.lat, g.lon).transpose() * Eigen::Vector3d(0.03, 0.0, 0.04);
  std::vector<io::PosRecord> pos;
  for (int q : {1, 1, 2, 7}) {
    io::PosRecord r;
    r.time = GpsTime::fromWeekSow(2300, 1000.0 + pos.size());
    r.ecef = truth + (q == 7 ? Eigen::Vector3d(5, 0, 0) : off);  // the bridged epoch far off: not scored
    r.quality = q;
    pos.push_back(r);
  }
  std::filesystem::create_directories(plan.dir + "/good");
  io::writePosFile(plan.dir + "/good/solution.pos", pos, io::PosFormat::Ecef, {});
  test::writeFile(plan.dir + "/good/slips.csv",
                  "gpst,sat,signal,detector,statistic,threshold,float_jump_cycles,repaired_cycles,status\n"
                  "1391000000.0,G05,L1C,residual_step,30,10,2.1,2,repaired\n"
                  "1391000001.0,G07,L1C,residual_step,30,10,-1.0,-1,repaired\n"
                  "1391000002.0,G09,L2W,lli,1,0,,,new_arc\n"
                  "1391000003.0,G10,L2W,residual_step,12,10,0.1,,rejected\n");
  io::writeTaskMarker(io::taskMarker(plan, plan.tasks[0], "done"), plan.tasks[0].fingerprint, 1.25, "");
  std::filesystem::create_directories(plan.dir + "/broken");
  test::writeFile(plan.dir + "/broken/solution.pos", "% nothing\n");
  io::writeTaskMarker(io::taskMarker(plan, plan.tasks[1], "done"), plan.tasks[1].fingerprint, 0.5, "");
  io::writeTaskMarker(io::taskMarker(plan, plan.tasks[2], "failed"), plan.tasks[2].fingerprint, 0.25, "exit code 1");

  const auto rows = io::summarizeCampaign(plan);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0].status, "done");
  EXPECT_EQ(rows[0].epochs, 3u);
  EXPECT_EQ(rows[0].fixed, 2u);
  EXPECT_EQ(rows[0].slipsRepaired, 2u);
  EXPECT_EQ(rows[0].slipsNewArc, 1u);
  ASSERT_TRUE(rows[0].horizontalRms);
  EXPECT_NEAR(*rows[0].horizontalRms, 0.03, 1e-4);  // .pos keeps ECEF to 0.1 mm
  EXPECT_NEAR(*rows[0].verticalRms, 0.04, 1e-4);
  EXPECT_EQ(rows[1].status, "unscored");
  EXPECT_DOUBLE_EQ(rows[1].seconds, 0.5);
  EXPECT_EQ(rows[2].status, "failed");
  EXPECT_EQ(rows[3].status, "pending");

  io::writeCampaignSummary(plan, rows);
  const std::string csv = test::readFile(plan.dir + "/campaign_summary.csv");
  const std::string header = "session,status,epochs,fixed,fixed_pct,slips_repaired,slips_new_arc,h_rms_m,v_rms_m,solve_s\n";
  ASSERT_EQ(csv.rfind(header + "good,done,3,2,66.67,2,1,0.030", 0), 0u) << csv;
  const std::string rest = csv.substr(csv.find('\n', header.size()) + 1);
  EXPECT_EQ(rest, "broken,unscored,,,,,,,,0.50\nfailed,failed,,,,,,,,0.25\nwaiting,pending,,,,,,,,0.00\n");
  const std::string json = test::readFile(plan.dir + "/campaign_summary.json");
  EXPECT_NE(json.find("{\"session\":\"good\",\"status\":\"done\",\"epochs\":3,\"fixed\":2,\"fixed_pct\":66.66666667,"
                      "\"slips_repaired\":2,\"slips_new_arc\":1,\"h_rms_m\":0.03"), std::string::npos) << json;
  EXPECT_NE(json.find("{\"session\":\"broken\",\"status\":\"unscored\",\"solve_s\":0.5}"), std::string::npos) << json;
}
