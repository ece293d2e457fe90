// `slipguard solve CONFIG.yaml`: the factor-graph RTK smoother over a whole session (batch).
// Keys of CONFIG.yaml: DESIGN.md "Solve configuration" and data/solve_example.yaml.
#include "command_registry.h"
#include "plot_script.h"

#include "slipguard/core/error.h"
#include "slipguard/graph/solve_run.h"
#include "slipguard/graph/window_run.h"
#include "slipguard/io/solve_config.h"
#include "slipguard/io/stop_signal.h"
#include "slipguard/io/stream_uri.h"

#include <cstdio>
#include <iostream>
#include <filesystem>
#include <memory>
#include <string>

namespace {

using namespace slipguard;

struct SolveCliOptions {
  std::string config;
  std::string out;
  std::string mode;
  int frequencies = 0;
  bool noImu = false;
  std::vector<int> imuSelect;
  bool plots = false;
  bool realtime = false;
};

void runSolveCommand(const SolveCliOptions& o) {
  io::SolveConfig config = io::readSolveConfig(o.config);
  if (!o.out.empty()) config.outputDir = o.out;
  if (!o.mode.empty()) config.mode = o.mode;
  if (o.frequencies > 0) config.frequencies = o.frequencies;
  if (o.noImu) config.imu.clear(), config.cluster.clear();
  if (!o.imuSelect.empty()) {
    if (config.imu.empty()) throw Error("--imu-select needs imu and cluster in the config", o.config);
    config.imuSelect = o.imuSelect;
  }
  if (o.realtime && config.mode != "window") throw Error("--realtime needs --mode window (or mode: window)", o.config);
  const bool live = config.liveInput();
  if (live && config.mode != "window")
    throw Error("a live rover or base stream (" + (io::isStreamUri(config.rover) ? config.rover : config.base) +
                    ") is solved as it comes: use --mode window (or mode: window)",
                o.config);
  if (live && o.realtime) throw Error("--realtime paces files; a live stream comes at its own rate (leave it out)", o.config);
  if (live) io::installStopSignals();  // Ctrl-C ends the run with its summary written
  WarningLog warnings;
  const bool window = config.mode == "window";
  // Status lines: --realtime prints them on stdout; a live stream's run on stderr.
  std::ostream* status = o.realtime ? &std::cout : live ? &std::cerr : nullptr;
  const graph::SolveRunReport r =
      window ? graph::runWindowSolve(config, warnings, {o.realtime, status})
             : graph::runSolve(config, warnings, cli::progressFor("solve"));
  const std::size_t gnssEpochs = r.epochs - r.bridgedEpochs;
  std::printf("solve: %zu epochs: %zu fixed (%.1f %%), %zu float, %zu code only", gnssEpochs, r.fixedEpochs,
              gnssEpochs ? 100.0 * r.fixedEpochs / gnssEpochs : 0.0, r.floatEpochs, r.codeOnlyEpochs);
  if (r.bridgedEpochs) std::printf("; %zu IMU-only in GNSS gaps (Q 7)", r.bridgedEpochs);
  std::printf("\n");
  if (window)
    std::printf("solve: window: %zu ambiguity arcs, %zu DD holds (fix and hold)\n", r.arcs, r.fixedAmbiguities);
  else
    std::printf("solve: %zu ambiguity arcs, %zu of %zu DD ambiguities fixed (ratio %.1f)%s%s\n", r.arcs,
                r.fixedAmbiguities, r.ddAmbiguities, r.ratio, r.fixingReason.empty() ? "" : ": ",
                r.fixingReason.c_str());
  if (window && r.unsettledSolves > 0)
    std::printf("solve: window: %zu per-epoch solves ended on the iteration budget still moving (those epochs are not "
                "called fixed; summary.json window.solves_not_converged)\n",
                r.unsettledSolves);
  else if (!r.converged)
    std::printf("solve: WARNING: the solver did not converge (see summary.json)\n");
  if (warnings.total() > 0) std::printf("solve: %s\n", warnings.summary().c_str());
  if (window)
    std::printf("solve: wrote %s/{solution.pos,solution_lagged.pos,slips.csv,summary.json} in %.2f s\n",
                config.outputDir.c_str(), r.totalSeconds);
  else
    std::printf("solve: wrote %s/{solution.pos,states.csv,residuals.csv,ambiguities.csv,slips.csv,summary.json} in %.2f s\n",
                config.outputDir.c_str(), r.totalSeconds);
  if (o.plots && window) {
    std::printf("solve: --plots draws the batch's states.csv and residuals.csv, which window mode does not write: no plot\n");
  } else if (o.plots) {
    const std::string dir = config.outputDir;
    if (cli::runPlotScript("plot_solution.py", {dir}))
      std::printf("solve: wrote %s/solution.png\n", dir.c_str());
  }
}

void setupSolve(CLI::App& app) {
  auto o = std::make_shared<SolveCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "solve", "Factor-graph RTK smoother over a whole session (batch) or a sliding window (--mode window): DD code/carrier/Doppler factors, ambiguity "
               "arcs, LAMBDA fixing with the batch covariance; writes solution.pos, states.csv, residuals.csv, "
               "ambiguities.csv, summary.json");
  cmd->add_option("config", o->config, "Solve configuration YAML (keys: DESIGN.md, data/solve_example.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "Output folder (overrides output_dir)");
  cmd->add_option("--mode", o->mode, "batch (default) or window")->check(CLI::IsMember({"batch", "window"}));
  cmd->add_option("--frequencies", o->frequencies, "Bands per system: 1, 2 or 3 (overrides frequencies)")
      ->check(CLI::Range(1, 3));
  auto* noImu = cmd->add_flag("--no-imu", o->noImu, "Ignore imu/cluster of the config (GNSS-only)");
  cmd->add_option("--imu-select", o->imuSelect, "IMU ids of the cluster to fuse, e.g. 0,1,2,3 or 0 (overrides imu_select)")
      ->delimiter(',')
      ->excludes(noImu);
  cmd->add_flag("--realtime", o->realtime,
                "Window mode: pace the input at its own epoch rate and print each epoch's solution (a live demo)");
  cmd->add_flag("--plots", o->plots, "Also write solution.png (tools/plot_solution.py, needs python3-matplotlib)");
  cmd->footer(
      "Streams (window mode): rover: and base: may be a URI instead of RINEX files:\n"
      "  PATH | file://PATH   a recorded RTCM 3 / UBX file (RINEX files as always)\n"
      "  -                    standard input\n"
      "  tcp://HOST:PORT      a TCP client\n"
      "  ntrip://[USER:PASSWORD@]HOST[:PORT]/MOUNT    NTRIP 2 client (ntrip1:// for NTRIP 1), Basic auth\n"
      "  serial://DEVICE[:BAUD]                       e.g. serial:///dev/ttyUSB0:115200 (8N1, raw)\n"
      "rover_format / base_format: rtcm3 | ubx | rinex (default: told by the first bytes). Lost streams are\n"
      "reopened with back-off (a data gap, warned stream_gap); CRC failures are counted and skipped.\n"
      "base_wait_s (0.5): wait for the base epoch of a rover epoch, then use the newest base epoch up to\n"
      "max_base_age_s (30) old; stream_timeout_s: end when the rover is silent that long (0: never;\n"
      "Ctrl-C ends the run too). output: [tcp://[HOST]:PORT] serves each epoch to any number of clients as\n"
      "output_format: nmea (GGA + RMC, default) or pos (.pos lines); status lines (fix, satellites, age of the\n"
      "base, latency) go to stderr. summary.json \"streams\" counts bytes, frames, CRC failures and gaps.");
  cmd->callback([o] { runSolveCommand(*o); });
}

const bool registered = slipguard::cli::registerCommand("solve", setupSolve);

}  // namespace
