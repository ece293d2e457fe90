// `slipguard simulate SCENARIO.yaml -o DIR`: runs a scenario (src/sim) and prints what it wrote.
#include "command_registry.h"

#include "slipguard/sim/scenario.h"
#include "slipguard/sim/simulator.h"

#include <iostream>
#include <memory>
#include <string>

namespace {

struct SimulateOptions {
  std::string scenario;
  std::string output = "sim_out";
};

void setupSimulate(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Simulate an IMU cluster and rover/base GNSS for a scenario, with truth (trajectory, IMU biases), slips and IMU faults");
  cmd->add_option("scenario", options->scenario, "Scenario YAML (see data/sim_drive.yaml for every key)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", options->output, "Output folder (created if missing)");
  cmd->callback([options] {
    const slipguard::sim::Scenario scenario = slipguard::sim::loadScenario(options->scenario);
    const slipguard::sim::SimulationSummary s = slipguard::sim::runSimulation(scenario, options->output, slipguard::cli::progressFor("simulate"));
    std::cout << "simulate: " << options->scenario << " -> " << options->output << "\n";
    std::cout << "  files:";
    for (const auto& f : s.files) std::cout << " " << f;
    std::cout << "\n  imu samples: " << s.imuSamples << " (" << scenario.board.imus.size() << " IMUs at "
              << scenario.board.rate_hz << " Hz";
    if (s.imuSaturated) std::cout << ", " << s.imuSaturated << " saturated";
    std::cout << ")\n";
    for (const slipguard::sim::ImuFaultSpec& f : scenario.board.faults)
      std::cout << "  fault: IMU " << f.imu << (f.type == slipguard::sim::ImuFaultSpec::Type::Stuck ? " stuck" : " bias step")
                << " from " << f.start_s << " s\n";
    std::cout << "  truth rows: " << s.truthRows << "\n";
    if (scenario.simulate_gnss) {
      std::cout << "  gnss epochs: " << s.gnssEpochs << " (" << scenario.gnss.rate_hz << " Hz), satellites: " << s.satellites
                << "\n  slips injected: " << s.slipsInjected << ", reacquisitions: " << s.reacquisitions << "\n";
    }
  });
}

const bool registered = slipguard::cli::registerCommand("simulate", setupSimulate);

}  // namespace
