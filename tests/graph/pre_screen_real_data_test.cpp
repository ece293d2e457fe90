// The slip pre-screens of readSession on real data: nagoya_static (two Septentrio receivers 1 m
// apart, 1 Hz, G+E+C+J, two bands) as recorded, where no slip is expected, and with one-cycle
// slips injected on L1 only (gnss/slip_injection.h), which the receivers never saw.
#include "solve_test_support.h"

#include "slipguard/gnss/doppler_phase_screen.h"
#include "slipguard/gnss/geometry_free_screen.h"
#include "slipguard/gnss/melbourne_wubbena_screen.h"
#include "slipguard/gnss/rinex_obs_reader.h"
#include "slipguard/gnss/rinex_obs_writer.h"
#include "slipguard/gnss/slip_injection.h"
#include "slipguard/graph/session_observations.h"

#include <algorithm>
#include <iostream>
#include <map>

namespace slipguard::test {
namespace {

io::SolveConfig nagoyaConfig(const std::string& dir, const std::string& rover, const std::string& name) {
  const std::string folder = testSubfolder(name);
  writeFile(folder + "/solve.yaml", "rover: " + rover + "\nbase: " + dir + "/base.obs\nnav: [" + dir +
                                        "/base.nav]\nbase_position_llh: [35.134707705, 136.977577939, 104.853]\n"
                                        "systems: [G, E, C, J]\nfrequencies: 2\n");
  return io::readSolveConfig(folder + "/solve.yaml");
}

graph::Session readNagoya(const io::SolveConfig& config) {
  WarningLog warnings;
  warnings.setSink(nullptr);
  return graph::readSession(config, warnings);
}

std::size_t flags(const graph::Session& session, const std::string& detector) {
  const auto it = session.preScreenFlags.find(detector);
  return it == session.preScreenFlags.end() ? 0 : it->second;
}

void print(const std::string& what, const graph::Session& session) {
  std::size_t carriers = 0;
  for (const auto& e : session.epochs) carriers += e.carriers.size();
  std::cout << what << ": " << carriers << " SD carriers; flags GF " << flags(session, "geometry_free") << ", MW "
            << flags(session, "melbourne_wubbena") << ", Doppler " << flags(session, "doppler") << "\n";
}

// Each screen alone over the session's carriers (readSession keeps only the first that fires),
// with readSession's options: flags at a slipped satellite (`slipped`) and elsewhere.
struct ScreenCounts {
  std::map<std::string, int> atSlips, elsewhere;
  std::map<std::string, double> largestRatio;  // statistic / threshold, away from the slips
};

ScreenCounts eachScreenAlone(const graph::Session& session, const io::SolveConfig& config,
                             const std::vector<gnss::InjectedSlip>& slips) {
  gnss::GeometryFreeScreenOptions gf;
  gf.carrierSigmaA = gf.carrierSigmaB = config.carrierSigmaM;
  gf.maxGap = 1.5 * std::max(session.interval, 1.0);
  gnss::MelbourneWubbenaScreenOptions mw;
  mw.codeSigmaA = mw.codeSigmaB = config.codeSigmaM;
  mw.carrierSigmaA = mw.carrierSigmaB = config.carrierSigmaM;
  mw.maxGap = gf.maxGap;
  gnss::DopplerPhaseScreenOptions dp;
  dp.carrierSigmaA = dp.carrierSigmaB = config.carrierSigmaM;
  dp.dopplerSigmaA = dp.dopplerSigmaB = config.dopplerSigmaMps;
  dp.maxGap = gf.maxGap;
  gnss::GeometryFreeScreen gfScreen(gf);
  gnss::MelbourneWubbenaScreen mwScreen(mw);
  gnss::DopplerPhaseScreen dpScreen(dp);
  ScreenCounts out;
  for (const auto& epoch : session.epochs) {
    auto count = [&](const std::string& detector, const gnss::SatId& sat, const std::string& signal, double statistic,
                     double threshold, bool slip) {
      bool slipped = false;
      for (const auto& s : slips) slipped |= s.time == epoch.time && s.sat == sat && (signal.empty() || s.signal == signal);
      if (slip) ++(slipped ? out.atSlips : out.elsewhere)[detector];
      if (!slipped) out.largestRatio[detector] = std::max(out.largestRatio[detector], statistic / threshold);
    };
    std::map<gnss::SatId, std::map<char, const graph::CarrierSingleDifference*>> bySat;
    std::vector<gnss::DopplerPhaseSample> samples;
    for (const auto& c : epoch.carriers) {
      bySat[c.sat][c.band] = &c;
      samples.push_back({c.sat, c.code, c.phaseCycles, c.dopplerHz, c.wavelength, epoch.geometry.at(c.sat).elevation});
    }
    for (const auto& [sat, carriers] : bySat) {
      const auto& bands = session.bands.at(sat.systemChar());
      if (bands.size() < 2 || !carriers.count(bands[0]) || !carriers.count(bands[1])) continue;
      const auto& a = *carriers.at(bands[0]);
      const auto& b = *carriers.at(bands[1]);
      const double el = epoch.geometry.at(sat).elevation;
      const auto g = gfScreen.test(sat, epoch.time, a.wavelength * a.phaseCycles - b.wavelength * b.phaseCycles, el);
      if (g) count("geometry_free", sat, "", g->statistic, g->threshold, g->slip);
      const auto m = mwScreen.test(sat, epoch.time,
                                   {a.phaseCycles, b.phaseCycles, a.codeMetres, b.codeMetres, a.wavelength, b.wavelength}, el);
      if (m) count("melbourne_wubbena", sat, "", m->statistic, m->threshold, m->slip);
    }
    const auto jumps = dpScreen.testEpoch(epoch.time, samples);
    for (std::size_t i = 0; i < jumps.size(); ++i)
      if (jumps[i])
        count("doppler", samples[i].sat, samples[i].signal, jumps[i]->statistic, jumps[i]->threshold, jumps[i]->slip);
  }
  return out;
}

int get(const std::map<std::string, int>& m, const std::string& detector) {
  const auto it = m.find(detector);
  return it == m.end() ? 0 : it->second;
}

void print(const std::string& what, const ScreenCounts& c) {
  std::cout << what << ", each screen alone:";
  for (const char* d : {"geometry_free", "melbourne_wubbena", "doppler"})
    std::cout << " " << d << " " << get(c.atSlips, d) << " at slips, " << get(c.elsewhere, d)
              << " elsewhere (largest statistic / threshold there " << (c.largestRatio.count(d) ? c.largestRatio.at(d) : 0.0)
              << ");";
  std::cout << "\n";
}

// As recorded: measured 0 / 0 / 0 flags (GF, MW, Doppler) over 18 059 SD carriers.
TEST(PreScreenRealData, NagoyaAsRecordedHasNearlyNoFlags) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  const auto config = nagoyaConfig(dir, dir + "/rover.obs", "clean");
  const auto session = readNagoya(config);
  print("nagoya as recorded", session);
  const auto alone = eachScreenAlone(session, config, {});
  print("nagoya as recorded", alone);
  EXPECT_LE(flags(session, "geometry_free"), 2u);
  EXPECT_LE(flags(session, "melbourne_wubbena"), 2u);
  EXPECT_LE(flags(session, "doppler"), 2u);
  // The configured noise is loose for these receivers: the largest statistic is 0.43 of the MW
  // threshold and 0.25 of the Doppler one. With 0.1 m code and 1 cm/s Doppler instead:
  io::SolveConfig quiet = config;
  quiet.codeSigmaM = 0.1;
  quiet.dopplerSigmaMps = 0.01;
  const auto tight = eachScreenAlone(session, quiet, {});
  print("nagoya as recorded, 0.1 m code and 1 cm/s Doppler", tight);
  // Measured: MW 5 false alarms (~8 600 tests at 1e-4: code multipath is not white 0.1 m),
  // Doppler 1 (~17 500 tests: as the rate says).
  EXPECT_LE(get(tight.elsewhere, "melbourne_wubbena"), 8);
  EXPECT_LE(get(tight.elsewhere, "doppler"), 3);
  EXPECT_LT(alone.largestRatio.at("melbourne_wubbena"), 0.6);
  EXPECT_LT(alone.largestRatio.at("doppler"), 0.4);
}

// 20 slips of +-1 cycle on L1C of the rover (G, E, J; not the first epoch), written to a copy.
std::vector<gnss::InjectedSlip> injectL1Slips(const std::string& in, const std::string& out) {
  WarningLog warnings;
  warnings.setSink(nullptr);
  gnss::RinexObsReader reader(in, &warnings);
  std::vector<gnss::ObservationEpoch> epochs;
  for (gnss::ObservationEpoch e; reader.next(e);) epochs.push_back(e);
  gnss::RandomSlipOptions options;
  options.count = 20;
  options.seed = 2024;
  options.maxCycles = 1;
  options.signals = {"L1C"};
  options.start = epochs.at(1).time;
  const auto slips = gnss::drawRandomSlips(options, epochs);
  gnss::applySlips(slips, epochs);
  gnss::RinexObsWriter writer(out, reader.header(), "pre_screen_real_data_test");
  for (const auto& e : epochs) writer.write(e);
  writer.close();
  return slips;
}

TEST(PreScreenRealData, NagoyaWithOneCycleL1SlipsInjected) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  const std::string copy = testSubfolder("obs") + "/rover_slipped.obs";
  const auto slips = injectL1Slips(dir + "/rover.obs", copy);
  const auto config = nagoyaConfig(dir, copy, "slipped");
  const auto session = readNagoya(config);
  print("nagoya with 20 L1 slips", session);
  const auto alone = eachScreenAlone(session, config, slips);
  print("nagoya with 20 L1 slips", alone);

  // Which slips reach the screens (the satellite above the mask, in both receivers, at the slip
  // and at the epoch before), and which screen flagged each of them first.
  std::map<std::string, int> caught;
  int testable = 0, flaggedElsewhere = 0;
  for (std::size_t i = 1; i < session.epochs.size(); ++i) {
    const auto& epoch = session.epochs[i];
    for (const auto& c : epoch.carriers) {
      bool injected = false, satelliteSlipped = false;
      for (const auto& s : slips) {
        injected |= s.time == epoch.time && s.sat == c.sat && s.signal == c.code;
        satelliteSlipped |= s.time == epoch.time && s.sat == c.sat;
      }
      bool before = false;
      for (const auto& p : session.epochs[i - 1].carriers) before |= p.sat == c.sat && p.code == c.code;
      if (injected && before) {
        ++testable;
        if (c.preScreen) ++caught[c.preScreen->detector];
      } else if (c.preScreen && !satelliteSlipped) {
        ++flaggedElsewhere;
      }
    }
  }
  std::cout << testable << " of " << slips.size() << " slips testable; caught first by GF " << caught["geometry_free"]
            << ", MW " << caught["melbourne_wubbena"] << ", Doppler " << caught["doppler"] << "; " << flaggedElsewhere
            << " flags elsewhere\n";
  // The other 8 fall on satellites below the mask or not tracked by the base.
  EXPECT_EQ(testable, 12);
  // A one-cycle L1 slip moves GF by 19 cm against a ~5 cm threshold: every one is found, by GF.
  EXPECT_EQ(caught["geometry_free"], testable);
  EXPECT_EQ(flaggedElsewhere, 0);
  // Alone, with the configured noise (0.3 m code, 5 cm/s Doppler), MW and Doppler see none of
  // them: their thresholds are ~2 wide-lane and ~1.6 L1 cycles.
  EXPECT_EQ(get(alone.atSlips, "geometry_free"), 12);
  EXPECT_EQ(get(alone.atSlips, "melbourne_wubbena"), 0);
  EXPECT_EQ(get(alone.atSlips, "doppler"), 0);
  // These receivers are quieter than that model (see the test above). With 0.1 m code and
  // 1 cm/s Doppler, measured: Doppler finds 11 of 12 (1 flag elsewhere, the false alarm of the
  // file as recorded), MW 5 of 12 (8 elsewhere: its 5 false alarms, and missed slips that
  // linger in an arc's mean until they fail later).
  io::SolveConfig quiet = config;
  quiet.codeSigmaM = 0.1;
  quiet.dopplerSigmaMps = 0.01;
  const auto tight = eachScreenAlone(session, quiet, slips);
  print("nagoya with 20 L1 slips, 0.1 m code and 1 cm/s Doppler", tight);
  EXPECT_GE(get(tight.atSlips, "doppler"), 10);
  EXPECT_LE(get(tight.elsewhere, "doppler"), 3);
  EXPECT_GE(get(tight.atSlips, "melbourne_wubbena"), 3);
}

}  // namespace
}  // namespace slipguard::test
