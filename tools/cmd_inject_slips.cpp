// `slipguard inject-slips IN.obs OUT.obs (--slips LIST | --random N --seed S ...) --truth-out
// slips_truth.csv`: real observations with integer cycle slips added to carrier phases (LLI
// untouched), and the slips' truth, so the slip detectors can be scored on real data.
#include "command_registry.h"

#include "slipguard/core/error.h"
#include "slipguard/gnss/rinex_obs_reader.h"
#include "slipguard/gnss/rinex_obs_writer.h"
#include "slipguard/gnss/slip_injection.h"
#include "slipguard/io/truth_file.h"

#include <cstdio>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace {

using namespace slipguard;

struct InjectOptions {
  std::string input, output, truthOut, slipList;
  std::size_t random = 0;
  std::uint64_t seed = 0;
  long maxCycles = 10;
  std::vector<std::string> signals;
  double bothBandsProbability = 0.0;
  std::string start, end;
};

std::vector<gnss::ObservationEpoch> readAllEpochs(gnss::RinexObsReader& reader) {
  std::vector<gnss::ObservationEpoch> epochs;
  for (gnss::ObservationEpoch epoch; reader.next(epoch);) epochs.push_back(epoch);
  return epochs;
}

void requireCarrierPhase(const gnss::ObservationHeader& header, const std::string& path) {
  std::string types;
  for (const auto& [system, codes] : header.types)
    for (const auto& code : codes) {
      if (gnss::isCarrierPhaseCode(code)) return;
      types += std::string(types.empty() ? "" : " ") + system + ":" + code;
    }
  throw Error("the file has no carrier-phase observation type (it has " + (types.empty() ? "none" : types) +
                  "): nothing to inject slips into",
              path);
}

std::optional<GpsTime> optionalTime(const std::string& text, const char* option) {
  if (text.empty()) return std::nullopt;
  try {
    return GpsTime::parse(text);
  } catch (const Error&) {
    throw Error(std::string(option) + ": expected GPST seconds such as 1403252718, got '" + text + "'");
  }
}

std::vector<gnss::InjectedSlip> chooseSlips(const InjectOptions& o, const std::vector<gnss::ObservationEpoch>& epochs) {
  // Library errors name the slip or the count; the option and the file are added here.
  const std::string option = o.slipList.empty() ? "--random" : "--slips";
  try {
    if (!o.slipList.empty()) return gnss::placeSlipRequests(gnss::parseSlipList(o.slipList), epochs);
    gnss::RandomSlipOptions r;
    r.count = o.random;
    r.seed = o.seed;
    r.maxCycles = o.maxCycles;
    r.signals = o.signals;
    r.bothBandsProbability = o.bothBandsProbability;
    r.start = optionalTime(o.start, "--start");
    r.end = optionalTime(o.end, "--end");
    return gnss::drawRandomSlips(r, epochs);
  } catch (const Error& e) {
    throw Error(option + ": " + e.message(), o.input);
  }
}

void runInjectSlips(const InjectOptions& o) {
  WarningLog warnings;
  gnss::RinexObsReader reader(o.input, &warnings);
  requireCarrierPhase(reader.header(), o.input);
  std::vector<gnss::ObservationEpoch> epochs = readAllEpochs(reader);
  if (epochs.empty()) throw Error("the file has no observation epoch", o.input);
  const std::vector<gnss::InjectedSlip> slips = chooseSlips(o, epochs);

  gnss::applySlips(slips, epochs);
  gnss::RinexObsWriter writer(o.output, reader.header(), "slipguard inject");
  for (const auto& epoch : epochs) writer.write(epoch);
  writer.close();

  std::vector<io::SlipTruth> truth;
  std::set<std::pair<std::size_t, gnss::SatId>> events;
  for (const auto& s : slips) {
    truth.push_back({s.time, s.sat.toString(), s.signal, s.cycles, 0, "injected"});
    events.insert({s.epochIndex, s.sat});
  }
  io::writeSlipsTruthCsv(o.truthOut, truth);
  std::printf("inject-slips: %zu slip events (satellite and epoch), %zu carrier jumps, in %zu epochs; wrote %s "
              "(RINEX 3.04) and %s\n",
              events.size(), slips.size(), epochs.size(), o.output.c_str(), o.truthOut.c_str());
  if (warnings.total() > 0)
    std::printf("inject-slips: %s (skipped epochs are not in the output)\n", warnings.summary().c_str());
}

const bool registered = cli::registerCommand("inject-slips", [](CLI::App& app) {
  auto o = std::make_shared<InjectOptions>();
  CLI::App* cmd = app.add_subcommand(
      "inject-slips",
      "Add integer cycle slips to a RINEX 2 or 3 observation file's carrier phases (LLI untouched) and write their "
      "truth. OUT is RINEX 3.04; a RINEX 2 file's L1/L2 are the RINEX 3 codes L1C/L2W (L2X with C2 and no P2)");
  cmd->add_option("IN", o->input, "Observation file (RINEX 2.10/2.11 or 3.0x)")->required()->check(CLI::ExistingFile);
  cmd->add_option("OUT", o->output, "Observation file with the slips (RINEX 3.04)")->required()->check(cli::OutputFile());
  auto* list = cmd->add_option("--slips", o->slipList,
                               "Slips WHEN:SAT:SIGNAL:CYCLES,... with WHEN the epoch's GPST seconds or @EPOCH_INDEX "
                               "(0-based), e.g. 1403252718:G05:L1C:3,@120:E11:L5Q:-2");
  auto* random = cmd->add_option("--random", o->random, "Number of random slip events (one satellite at one epoch each)")
                     ->check(CLI::PositiveNumber);
  auto* seed = cmd->add_option("--seed", o->seed, "Seed of the random slips (the same seed gives the same slips)");
  auto* maxCycles = cmd->add_option("--max-cycles", o->maxCycles, "Largest |cycles| of a random slip (default 10)")
                        ->check(CLI::PositiveNumber);
  auto* signals = cmd->add_option("--signals", o->signals, "Carriers that may slip, e.g. L1C,L2W (default: all)")
                      ->delimiter(',');
  auto* both = cmd->add_option("--both-bands-probability", o->bothBandsProbability,
                               "Chance that a random event slips all the satellite's carriers by the same jump "
                               "(default 0: one carrier)")
                   ->check(CLI::Range(0.0, 1.0));
  auto* start = cmd->add_option("--start", o->start, "Random slips at epochs from this GPST second on");
  auto* end = cmd->add_option("--end", o->end, "Random slips at epochs up to this GPST second");
  cmd->add_option("--truth-out", o->truthOut, "Slip truth to write (slips_truth.csv, kind=injected, lli=0)")
      ->required()
      ->check(cli::OutputFile());
  list->excludes(random);
  random->needs(seed);
  for (auto* randomOnly : {seed, maxCycles, signals, both, start, end}) randomOnly->needs(random);
  cmd->callback([o, list, random] {
    if (list->count() == 0 && random->count() == 0)
      throw Error("inject-slips: give the slips with --slips LIST or --random N --seed S");
    runInjectSlips(*o);
  });
});

}  // namespace
