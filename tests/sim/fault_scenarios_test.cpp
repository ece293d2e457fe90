// The shipped fault scenarios (data/sim_imu_fault.yaml, data/sim_imu_stuck.yaml): the demo drive
// with one IMU failing at 150 s, so that a healthy and a faulty solve can be compared. They must
// stay the demo drive apart from board.faults, and the fusion (imu/, with its fault exclusion)
// must exclude the failing IMU from the fault on and nothing else, or they do not test what
// they are for.
#include "test_support.h"

#include "slipguard/core/warnings.h"
#include "slipguard/imu/cluster_description.h"
#include "slipguard/imu/cluster_fusion.h"
#include "slipguard/imu/imu_log.h"
#include "slipguard/sim/scenario.h"
#include "slipguard/sim/simulator.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

namespace slipguard::sim {
namespace {

// Structural equality of two YAML trees (scalars as text; comments and styles do not count).
bool sameYaml(const YAML::Node& a, const YAML::Node& b, const std::string& where, std::string& diff) {
  if (a.Type() != b.Type()) return diff = where + ": different kinds", false;
  if (a.IsScalar()) return a.Scalar() == b.Scalar() || (diff = where + ": " + a.Scalar() + " vs " + b.Scalar(), false);
  if (a.size() != b.size()) return diff = where + ": different sizes", false;
  if (a.IsSequence()) {
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!sameYaml(a[i], b[i], where + "[" + std::to_string(i) + "]", diff)) return false;
    return true;
  }
  for (const auto& kv : a) {
    const std::string key = kv.first.as<std::string>();
    if (!b[key]) return diff = where + "." + key + ": missing", false;
    if (!sameYaml(kv.second, b[key], where + "." + key, diff)) return false;
  }
  return true;
}

TEST(FaultScenarios, AreTheDemoDriveApartFromTheFault) {
  const YAML::Node drive = YAML::LoadFile(slipguard::test::sourceDir() + "/data/sim_drive.yaml");
  for (const char* name : {"/data/sim_imu_fault.yaml", "/data/sim_imu_stuck.yaml"}) {
    YAML::Node faulty = YAML::LoadFile(slipguard::test::sourceDir() + name);
    ASSERT_TRUE(faulty["board"]["faults"]) << name;
    ASSERT_FALSE(drive["board"]["faults"]);
    faulty["board"].remove("faults");
    std::string diff;
    EXPECT_TRUE(sameYaml(drive, faulty, name, diff)) << diff;
  }
}

// The fusion's exclusions of a shipped scenario's IMU log (GNSS off: only the IMU side matters).
imu::FusionResult fuseShipped(const std::string& name, Scenario& scenario) {
  const std::string dir = slipguard::test::scratchDir();
  scenario = loadScenario(slipguard::test::sourceDir() + name);
  scenario.simulate_gnss = false;
  runSimulation(scenario, dir);
  WarningLog warnings;
  warnings.setSink(nullptr);
  const imu::ClusterDescription cluster = imu::readClusterDescription(dir + "/cluster.yaml");
  return imu::ClusterFusion(cluster, imu::FusionOptions{}).fuseLog(imu::readImuLog(dir + "/imu.csv", warnings), warnings);
}

void expectExcludedFromTheFaultOn(const imu::FusionResult& r, const Scenario& s, const std::string& kind) {
  ASSERT_EQ(s.board.faults.size(), 1u);
  const ImuFaultSpec& fault = s.board.faults[0];
  ASSERT_EQ(r.faults.size(), 1u) << "expected one exclusion, of IMU " << fault.imu;
  const imu::FaultInterval& f = r.faults[0];
  EXPECT_EQ(f.imu, fault.imu);
  EXPECT_EQ(f.kind, kind);
  // Measured: onset 149.98 s (bias step: the 0.2 s test window that first fails starts just
  // before the step), 149.99 s (stuck: the last moving sample); both to the last epoch.
  EXPECT_NEAR(r.epochs[f.onset] - s.start, fault.start_s, 0.25);
  EXPECT_LT(r.epochs[f.detected] - r.epochs[f.onset], 0.3);
  EXPECT_EQ(f.end, r.epochs.size() - 1);
  for (const auto& [id, excluded] : r.excluded) {
    if (id == fault.imu) continue;
    for (std::uint8_t e : excluded) ASSERT_EQ(e, 0) << "IMU " << id << " excluded too";
  }
}

TEST(FaultScenarios, FusionExcludesTheBiasStepImuFromTheStepOn) {
  Scenario s;
  const imu::FusionResult r = fuseShipped("/data/sim_imu_fault.yaml", s);
  expectExcludedFromTheFaultOn(r, s, "inconsistent");
}

TEST(FaultScenarios, FusionExcludesTheStuckImuFromTheFaultOn) {
  Scenario s;
  const imu::FusionResult r = fuseShipped("/data/sim_imu_stuck.yaml", s);
  expectExcludedFromTheFaultOn(r, s, "stuck");
}

}  // namespace
}  // namespace slipguard::sim
