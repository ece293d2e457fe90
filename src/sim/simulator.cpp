#include "slipguard/sim/simulator.h"

#include "slipguard/core/frames.h"
#include "slipguard/io/atomic_file.h"
#include "slipguard/gnss/ephemeris_store.h"
#include "slipguard/gnss/rinex_nav.h"
#include "slipguard/sim/gnss_simulator.h"
#include "slipguard/sim/imu_cluster_simulator.h"
#include "slipguard/sim/nominal_constellation.h"
#include "slipguard/sim/imu_kinematics.h"
#include "slipguard/sim/output_files.h"
#include "slipguard/sim/seeds.h"
#include "slipguard/sim/trajectory.h"

#include <cmath>
#include <filesystem>

namespace slipguard::sim {

Trajectory makeTrajectory(const Scenario& scenario) {
  const Eigen::Vector3d origin = enuToEcef(scenario.rover_start_enu_m, scenario.base_ecef);
  return Trajectory(origin, scenario.initial_heading_rad, scenario.segments, scenario.vibration,
                    static_cast<unsigned>(streamSeed(scenario.seed, kSeedVibration)));
}

namespace {

// Everything is written into a staging folder inside the output folder and moved into place
// only when the whole run succeeded, so a failed run leaves no half set of outputs behind.
class StagingFolder {
 public:
  explicit StagingFolder(const std::filesystem::path& out) : out_(out), path_(out / ".simulate_partial") {
    std::filesystem::remove_all(path_);
    io::ensureDirectory(path_.string());
  }
  ~StagingFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  const std::filesystem::path& path() const { return path_; }
  void commit(const std::vector<std::string>& files) {
    for (const auto& f : files) std::filesystem::rename(path_ / f, out_ / f);
  }

 private:
  std::filesystem::path out_, path_;
};

SimulationSummary simulateInto(const Scenario& scenario, const std::filesystem::path& dir, const io::ProgressFn& progress);

}  // namespace

SimulationSummary runSimulation(const Scenario& scenario, const std::string& outputDir,
                                const io::ProgressFn& progress) {
  io::ensureDirectory(outputDir);
  StagingFolder staging(outputDir);
  const SimulationSummary summary = simulateInto(scenario, staging.path(), progress);
  staging.commit(summary.files);
  return summary;
}

namespace {

SimulationSummary simulateInto(const Scenario& scenario, const std::filesystem::path& dir,
                               const io::ProgressFn& progress) {
  SimulationSummary summary;
  const Trajectory trajectory = makeTrajectory(scenario);

  {  // IMU cluster log, streamed.
    ImuClusterSimulator imus(scenario, trajectory);
    const bool counts = !imus.models().empty() && imus.models().front().quantised();
    io::AtomicFile file((dir / "imu.csv").string());
    ImuCsvWriter writer(file.stream(), counts);
    io::AtomicFile biasFile((dir / "imu_bias_truth.csv").string());
    BiasTruthWriter biasWriter(biasFile.stream(), scenario.board, imus.models());
    const auto periodUs = static_cast<std::int64_t>(std::llround(1e6 / scenario.board.rate_hz));
    const auto endUs = static_cast<std::int64_t>(std::llround(scenario.duration_s * 1e6));
    const std::size_t totalRows = static_cast<std::size_t>(endUs / periodUs + 1) * scenario.board.imus.size();
    std::size_t rows = 0;
    imus.run([&](const ImuRow& row) {
      writer.write(row);
      if (progress && (++rows % 4096 == 0 || rows == totalRows)) progress("imu", rows, totalRows);
    }, [&](const BiasTruthRow& row) { biasWriter.write(row); });
    file.commit();
    summary.files.push_back("imu.csv");
    biasFile.commit();
    summary.files.push_back("imu_bias_truth.csv");
    summary.imuSamples = writer.rows();
    summary.imuSaturated = imus.saturatedSamples();
    writeClusterYaml((dir / "cluster.yaml").string(), scenario.board, scenario.board.error_model);
    summary.files.push_back("cluster.yaml");
    if (scenario.board.error_model) {
      for (std::size_t i = 0; i < scenario.board.imus.size(); ++i) {
        const std::string name = "calib_imu" + std::to_string(scenario.board.imus[i].id) + ".yaml";
        writeCalibrationYaml((dir / name).string(), imus.models()[i].calibration());
        summary.files.push_back(name);
      }
    }
  }

  {  // Truth: antenna phase centre and board attitude.
    io::AtomicFile file((dir / "truth.csv").string());
    writeTruthHeader(file.stream());
    const auto periodUs = static_cast<std::int64_t>(std::llround(1e6 / scenario.truth_rate_hz));
    const auto endUs = static_cast<std::int64_t>(std::llround(scenario.duration_s * 1e6));
    for (std::int64_t us = 0; us <= endUs; us += periodUs) {
      const BoardKinematics b = trajectory.at(static_cast<double>(us) * 1e-6);
      TruthRow row;
      row.time = addMicroseconds(scenario.start, us);
      pointOnBoard(b, scenario.board.lever_arm_antenna_m, row.position, row.velocity);
      row.q_eb = Eigen::Quaterniond(b.R_eb);
      writeTruthRow(file.stream(), row);
      ++summary.truthRows;
    }
    file.commit();
    summary.files.push_back("truth.csv");
  }

  if (scenario.simulate_gnss) {
    // Navigation data: the scenario's broadcast file (copied as is), or the nominal
    // constellation written as RINEX 3.04 by the gnss module's writer.
    gnss::NavigationData nav;
    const std::string navPath = (dir / "brdc.nav").string();
    if (!scenario.gnss.nav_file.empty()) {
      nav = gnss::readRinexNav(scenario.gnss.nav_file);
      std::filesystem::copy_file(scenario.gnss.nav_file, navPath, std::filesystem::copy_options::overwrite_existing);
    } else {
      nav = nominalConstellation(scenario.gnss.systems, scenario.start, scenario.duration_s, scenario.seed);
      gnss::writeRinexNav3File(navPath, nav, "slipguard simulate");
    }
    summary.files.push_back("brdc.nav");
    const gnss::EphemerisStore store(nav);
    GnssSimulator gnssSim(scenario, trajectory, store, nav.ionosphere);
    const GnssRunSummary g = gnssSim.run((dir / "rover.obs").string(), (dir / "base.obs").string(), progress);
    summary.files.push_back("rover.obs");
    summary.files.push_back("base.obs");
    writeSlipsTruth((dir / "slips_truth.csv").string(), gnssSim.slips());
    summary.files.push_back("slips_truth.csv");
    writeAmbiguitiesTruth((dir / "ambiguities_truth.csv").string(), gnssSim.ambiguities());
    summary.files.push_back("ambiguities_truth.csv");
    writeIonosphereTruth((dir / "ionosphere_truth.csv").string(), gnssSim.ionosphere());
    summary.files.push_back("ionosphere_truth.csv");
    if (!gnssSim.wetDelays().empty()) {
      writeWetDelayTruth((dir / "wet_delay_truth.csv").string(), gnssSim.wetDelays());
      summary.files.push_back("wet_delay_truth.csv");
    }
    summary.gnssEpochs = g.epochs;
    summary.satellites = g.roverSatellites;
    summary.slipsInjected = g.injected;
    summary.reacquisitions = g.reacquisitions;
  }

  {  // The scenario as it ran.
    io::AtomicFile file((dir / "scenario.yaml").string());
    file.stream() << scenario.text;
    file.commit();
    summary.files.push_back("scenario.yaml");
  }
  return summary;
}

}  // namespace
}  // namespace slipguard::sim
