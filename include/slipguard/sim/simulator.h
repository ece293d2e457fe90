#pragma once
// `slipguard simulate`: runs a scenario and writes its outputs into a folder —
// imu.csv, imu_bias_truth.csv (each IMU's bias left after calibration, with any fault step),
// cluster.yaml, calib_imuN.yaml (error model on), truth.csv, scenario.yaml (the text it ran), and
// with GNSS on: rover.obs, base.obs, brdc.nav (the navigation file used), slips_truth.csv and
// ambiguities_truth.csv (every carrier's true integer, output_files.h).
#include "slipguard/io/progress.h"
#include "slipguard/sim/scenario.h"
#include "slipguard/sim/trajectory.h"

#include <string>
#include <vector>

namespace slipguard::sim {

struct SimulationSummary {
  std::vector<std::string> files;  // written, relative to the output folder
  std::size_t imuSamples = 0;
  std::size_t imuSaturated = 0;
  std::size_t truthRows = 0;
  std::size_t gnssEpochs = 0;
  std::size_t satellites = 0;          // distinct satellites observed by the rover
  std::size_t slipsInjected = 0;
  std::size_t reacquisitions = 0;
};

/// The scenario's trajectory (board origin at rover_start_enu_m from the base).
Trajectory makeTrajectory(const Scenario& scenario);

/// `progress` is told the IMU rows written (stage "imu") of the scenario's total.
SimulationSummary runSimulation(const Scenario& scenario, const std::string& outputDir,
                                const io::ProgressFn& progress = {});

}  // namespace slipguard::sim
