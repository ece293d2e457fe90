// `slipguard evaluate`: scores a solution (.pos) against truth (truth.csv or a fixed point) and,
// optionally, the slip decisions (slips.csv) against slips_truth.csv, by slip size and (with the
// rover's observations) reacquisitions by outage length; with the solve's ambiguities.csv, only
// the slips on carriers the solve observed; with ambiguities.csv and the true integers
// (ambiguities_truth.csv), every fixed DD right or wrong. Prints one JSON object.
#include "command_registry.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/error.h"
#include "slipguard/core/frames.h"
#include "slipguard/gnss/carrier_outages.h"
#include "slipguard/gnss/known_position_dd_truth.h"
#include "slipguard/gnss/rinex_nav.h"
#include "slipguard/gnss/rinex_obs_reader.h"
#include "slipguard/io/ambiguity_scoring.h"
#include "slipguard/io/pos_file.h"
#include "slipguard/io/solution_scoring.h"
#include "slipguard/io/truth_file.h"

#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace {

using namespace slipguard;

struct EvaluateOptions {
  std::string solution, truthCsv, slips, slipsTruth, rover, observed, ambiguities, ambiguitiesTruth;
  std::vector<double> truthLlh, truthEcef, baseEcef;
  std::vector<std::string> truthFrom;  // rover.obs base.obs nav...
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

std::vector<gnss::ObservationEpoch> readEpochs(const std::string& path) {
  gnss::RinexObsReader reader(path);
  std::vector<gnss::ObservationEpoch> epochs;
  for (gnss::ObservationEpoch e; reader.next(e);) epochs.push_back(e);
  if (epochs.empty()) throw Error("no observation epoch", path);
  return epochs;
}

// Real static data: the true DDs from the rover's known point (--truth-ecef / --truth-llh) and
// the base's (--base-ecef), gnss/known_position_dd_truth.h.
io::AmbiguityScore scoreFromKnownPositions(const EvaluateOptions& o, const std::vector<io::AmbiguityArcRow>& rows,
                                           const std::vector<io::SlipDecision>& decisions) {
  const Eigen::Vector3d rover =
      !o.truthEcef.empty() ? Eigen::Vector3d(o.truthEcef[0], o.truthEcef[1], o.truthEcef[2])
                           : geodeticToEcef({o.truthLlh[0] * constants::kDegToRad, o.truthLlh[1] * constants::kDegToRad,
                                             o.truthLlh[2]});
  const Eigen::Vector3d base(o.baseEcef[0], o.baseEcef[1], o.baseEcef[2]);
  const gnss::NavigationData nav =
      gnss::readRinexNavFiles(std::vector<std::string>(o.truthFrom.begin() + 2, o.truthFrom.end()));
  const gnss::EphemerisStore store(nav);
  const gnss::KnownPositionCarrierTruth truth(readEpochs(o.truthFrom[0]), readEpochs(o.truthFrom[1]), store, rover, base);
  return io::scoreFixedDds(rows, gnss::knownPositionDdTruth(truth, decisions));
}

void runEvaluate(const EvaluateOptions& o) {
  // Usage errors before any file is read.
  if (!o.ambiguities.empty() && o.ambiguitiesTruth.empty() && o.truthFrom.empty())
    throw Error("evaluate: --ambiguities needs --ambiguities-truth FILE or --ambiguities-truth-from ROVER BASE NAV...");
  if (!o.truthFrom.empty() && o.truthLlh.empty() && o.truthEcef.empty())
    throw Error("evaluate: --ambiguities-truth-from needs the rover's known point (--truth-ecef or --truth-llh)");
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

  // Fixed DDs against the true integers; common shifts from the solve's slips.csv (--slips, or
  // the one beside ambiguities.csv).
  std::optional<io::AmbiguityScore> integers;
  if (!o.ambiguities.empty()) {
    const std::vector<io::AmbiguityArcRow> rows = io::readAmbiguitiesCsv(o.ambiguities);
    std::string slipsPath = o.slips;
    const auto beside = std::filesystem::path(o.ambiguities).parent_path() / "slips.csv";
    if (slipsPath.empty() && std::filesystem::exists(beside)) slipsPath = beside.string();
    const std::vector<io::SlipDecision> decisions = slipsPath.empty() ? std::vector<io::SlipDecision>{} : io::readSlipsCsv(slipsPath);
    if (!o.ambiguitiesTruth.empty()) {
      const io::AmbiguityTruthTable table(io::readAmbiguitiesTruthCsv(o.ambiguitiesTruth));
      integers = io::scoreFixedDds(rows, io::simulatedDdTruth(table, io::commonShifts(decisions, table, rows)));
    } else {
      integers = scoreFromKnownPositions(o, rows, decisions);
    }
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
    std::printf(", \"false_alarms_by_status\": {\"rejected\": %zu, \"new_arc\": %zu, \"repaired\": %zu}",
                s.falseRejected, s.falseNewArcs, s.falseRepairs);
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
  if (integers) {
    const io::AmbiguityScore& g = *integers;
    std::printf(", \"ambiguities\": {\"fixed_dd\": %zu, \"right\": %zu, \"wrong\": %zu, \"unknown\": %zu, \"wrong_dds\": [",
                g.fixedDd, g.right, g.wrong, g.unknown);
    for (std::size_t i = 0; i < g.wrongDds.size(); ++i) {
      const io::WrongDd& w = g.wrongDds[i];
      std::printf("%s{\"arc\": %d, \"sat\": \"%s\", \"signal\": \"%s\", \"first_gpst\": \"%s\", \"ref_arc\": %d, "
                  "\"ref_sat\": \"%s\", \"fixed\": %ld, \"truth\": %ld, \"offset_cycles\": %ld}",
                  i ? ", " : "", w.arc.arc, w.arc.sat.c_str(), w.arc.signal.c_str(), w.arc.first.toString(3).c_str(),
                  w.ref.arc, w.ref.sat.c_str(), w.fixed, w.truth, w.fixed - w.truth);
    }
    std::printf("]");
    if (g.normalizedFloatErrors > 0)
      std::printf(", \"float_error_normalized_rms\": %.3f, \"float_errors\": %zu", g.normalizedFloatErrorRms, g.normalizedFloatErrors);
    std::printf("}");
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
  auto* ambiguities = cmd->add_option("--ambiguities", options->ambiguities,
                                      "The solve's ambiguities.csv: score every fixed DD against the true integers "
                                      "(common-shift repairs from --slips or the slips.csv beside it)")
                         ->check(CLI::ExistingFile);
  auto* ambiguitiesTruth =
      cmd->add_option("--ambiguities-truth", options->ambiguitiesTruth,
                      "True integers (ambiguities_truth.csv: gpst,receiver,sat,signal,integer)")
          ->check(CLI::ExistingFile);
  auto* truthFrom = cmd->add_option("--ambiguities-truth-from", options->truthFrom,
                                    "Real static data: ROVER.obs BASE.obs NAV...: true DDs from the known points "
                                    "(the rover's --truth-ecef/--truth-llh and --base-ecef), where within 0.1 cycle "
                                    "of an integer")
                       ->expected(3, 1 << 20)
                       ->check(CLI::ExistingFile);
  auto* baseEcef = cmd->add_option("--base-ecef", options->baseEcef, "The base's known point: ECEF x y z (m)")->expected(3);
  ambiguitiesTruth->needs(ambiguities);
  truthFrom->needs(ambiguities)->needs(baseEcef)->excludes(ambiguitiesTruth);
  baseEcef->needs(truthFrom);
  observed->needs(slips);
  slips->needs(slipsTruth);
  slipsTruth->needs(slips);
  rover->needs(slips);
  cmd->callback([options] { runEvaluate(*options); });
});

}  // namespace
