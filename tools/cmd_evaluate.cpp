// `slipguard evaluate`: scores a solution (.pos) against truth (truth.csv or a fixed point) and,
// optionally, the slip decisions (slips.csv) against slips_truth.csv, by slip size and (with the
// rover's observations) reacquisitions by outage length; with the solve's ambiguities.csv, only
// the slips on carriers the solve observed. Prints one JSON object.
#include "command_registry.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/error.h"
#include "slipguard/core/frames.h"
#include "slipguard/gnss/carrier_outages.h"
#include "slipguard/io/pos_file.h"
#include "slipguard/io/solution_scoring.h"
#include "slipguard/io/truth_file.h"

#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace {

using namespace slipguard;

struct EvaluateOptions {
  std::string solution, truthCsv, slips, slipsTruth, rover, observed;
  std::vector<double> truthLlh, truthEcef;
};

using TruthLookup = std::function<std::optional<Eigen::Vector3d>(const GpsTime&)>;

TruthLookup makeTruthLookup(const EvaluateOptions& o, std::vector<io::TruthRecord>& storage) {
  if (!o.truthCsv.empty()) {
    storage = io::readTruthCsv(o.truthCsv);
    return [&storage](const GpsTime& t) -> std::optional<Eigen::Vector3d> {
      Eigen::Vector3d p;
      if (io::interpolateTruth(storage, t, p)) return p;
      return std::nullopt;
    };
  }
  Eigen::Vector3d point;
  if (!o.truthLlh.empty()) {
    point = geodeticToEcef({o.truthLlh[0] * constants::kDegToRad, o.truthLlh[1] * constants::kDegToRad, o.truthLlh[2]});
  } else if (!o.truthEcef.empty()) {
    point = {o.truthEcef[0], o.truthEcef[1], o.truthEcef[2]};
  } else {
    throw Error("evaluate: give the truth with --truth FILE, --truth-llh LAT LON H or --truth-ecef X Y Z");
  }
  return [point](const GpsTime&) { return std::optional<Eigen::Vector3d>(point); };
}

void runEvaluate(const EvaluateOptions& o) {
  std::vector<io::TruthRecord> truthStorage;
  const TruthLookup truthAt = makeTruthLookup(o, truthStorage);  // first: a missing truth is a usage error
  const std::vector<io::PosRecord> records = io::readPosFile(o.solution);
  std::vector<io::SolutionPoint> points;
  points.reserve(records.size());
  for (const auto& r : records) points.push_back({r.time, r.ecef, r.quality});

  const io::AccuracyScore a = io::scoreAccuracy(points, truthAt);
  if (a.epochs == 0) throw Error("no solution epoch falls inside the truth's time span", o.solution);

  // Every input is read before the first character is printed: bad input prints no half JSON.
  std::optional<io::SlipScore> slips;
  std::size_t notObserved = 0;
  if (!o.slips.empty()) {
    std::optional<gnss::CarrierOutages> outages;
    if (!o.rover.empty()) outages.emplace(o.rover);
    io::OutageLookup outageOf;
    if (outages) outageOf = [&outages](const io::SlipTruth& s) { return outages->before(s.sat, s.signal, s.time); };
    std::vector<io::SlipTruth> truth = io::readSlipsTruthCsv(o.slipsTruth);
    const std::size_t all = truth.size();
    if (!o.observed.empty()) truth = io::slipsOnObservedCarriers(truth, o.observed);
    notObserved = all - truth.size();
    slips = io::scoreSlips(io::readSlipsCsv(o.slips), truth, 0.5, outageOf);
  }

  std::printf("{\"epochs\": %zu, \"fix_rate\": %.4f, \"h_rms_m\": %.4f, \"v_rms_m\": %.4f, \"h_p95_m\": %.4f, "
              "\"wrong_fix_rate\": %.4f",
              a.epochs, a.fixRate, a.horizontalRms, a.verticalRms, a.horizontalP95, a.wrongFixRate);
  if (a.bridged)
    std::printf(", \"imu_bridged_epochs\": %zu, \"imu_bridged_h_rms_m\": %.4f, \"imu_bridged_h_max_m\": %.4f", a.bridged,
                a.bridgedHorizontalRms, a.bridgedHorizontalMax);
  if (slips) {
    const io::SlipScore& s = *slips;
    std::printf(", \"injected\": %zu, \"detected\": %zu, \"repaired_exact\": %zu, \"false_alarms\": %zu, "
                "\"missed\": %zu",
                s.injected, s.detected, s.repairedExact, s.falseAlarms, s.missed);
    if (!o.observed.empty()) std::printf(", \"not_observed\": %zu", notObserved);
    std::printf(", \"by_size\": {");
    for (int c = 0; c < 4; ++c)
      std::printf("%s\"%s\": {\"injected\": %zu, \"detected\": %zu, \"repaired_exact\": %zu}", c ? ", " : "",
                  io::kSlipSizeClasses[c], s.bySize[c].injected, s.bySize[c].detected, s.bySize[c].repairedExact);
    std::printf("}");
    if (!o.rover.empty()) {
      std::printf(", \"by_outage\": {");
      for (int c = 0; c < 6; ++c)
        std::printf("%s\"%s\": {\"reacquired\": %zu, \"detected\": %zu, \"repaired_exact\": %zu}", c ? ", " : "",
                    io::kOutageClasses[c], s.byOutage[c].reacquired, s.byOutage[c].detected,
                    s.byOutage[c].repairedExact);
      std::printf("}");
    }
  }
  std::printf("}\n");
}

const bool registered = cli::registerCommand("evaluate", [](CLI::App& app) {
  auto options = std::make_shared<EvaluateOptions>();
  CLI::App* cmd = app.add_subcommand("evaluate", "Score a solution against truth: fix rate, accuracy, slips (JSON)");
  cmd->add_option("--solution", options->solution, "Solution file (RTKLIB .pos)")->required()->check(CLI::ExistingFile);
  auto* truth = cmd->add_option("--truth", options->truthCsv, "Truth trajectory (truth.csv)")->check(CLI::ExistingFile);
  auto* llh = cmd->add_option("--truth-llh", options->truthLlh, "Fixed true position: lat lon (deg) h (m)")->expected(3);
  auto* ecef = cmd->add_option("--truth-ecef", options->truthEcef, "Fixed true position: ECEF x y z (m)")->expected(3);
  truth->excludes(llh)->excludes(ecef);
  llh->excludes(ecef);
  auto* slips = cmd->add_option("--slips", options->slips, "Slip decisions (slips.csv)")->check(CLI::ExistingFile);
  auto* slipsTruth =
      cmd->add_option("--slips-truth", options->slipsTruth, "Slip truth (slips_truth.csv)")->check(CLI::ExistingFile);
  auto* rover = cmd->add_option("--rover", options->rover,
                                "Rover observations (RINEX): score reacquisitions by outage length (by_outage)")
                   ->check(CLI::ExistingFile);
  auto* observed = cmd->add_option("--observed", options->observed,
                                   "The solve's ambiguities.csv: score only the slips on carriers it observed "
                                   "(not_observed counts the others)")
                      ->check(CLI::ExistingFile);
  observed->needs(slips);
  slips->needs(slipsTruth);
  slipsTruth->needs(slips);
  rover->needs(slips);
  cmd->callback([options] { runEvaluate(*options); });
});

}  // namespace
