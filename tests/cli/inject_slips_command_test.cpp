// `slipguard inject-slips` end to end on real files: the output, read back, differs from the
// input exactly by the truth's jumps (every later epoch of the carrier, nothing else, LLI as it
// was); one seed gives one file; bad input fails with exit 1, a message naming the file or the
// option, and nothing written.
#include "gnss/observation_compare.h"
#include "slipguard/gnss/rinex_obs_writer.h"
#include "slipguard/gnss/slip_injection.h"
#include "slipguard/io/truth_file.h"
#include "test_support.h"

#include <filesystem>
#include <map>
#include <set>

using namespace slipguard;

namespace {

const char* kNagoya = "nagoya_static/rover.obs";
const char* kGeonet = "geonet_0759_3040/30400920.05o";

std::string inject(const std::string& in, const std::string& out, const std::string& truth, const std::string& how,
                   int* code) {
  std::string log;
  *code = test::runCommand(test::slipguardBinary() + " inject-slips " + in + " " + out + " --truth-out " + truth + " " + how,
                           &log);
  return log;
}

// Checks that `out` is `in` plus the jumps of `truthPath`, and returns the truth.
std::vector<io::SlipTruth> expectOutputIsInputPlusTruth(const std::string& in, const std::string& out,
                                                        const std::string& truthPath) {
  const auto before = test::readAllEpochs(in);
  const auto after = test::readAllEpochs(out);
  const auto truth = io::readSlipsTruthCsv(truthPath);
  std::map<std::pair<std::string, std::string>, std::vector<std::pair<GpsTime, long>>> jumps;
  for (const auto& s : truth) {
    EXPECT_EQ(s.kind, "injected");
    EXPECT_EQ(s.lli, 0);
    EXPECT_NE(s.cycles, 0);
    jumps[{s.sat, s.signal}].push_back({s.time, s.cycles});
  }
  const test::ExpectedShift shift = [&](std::size_t e, const gnss::SatId& sat, const std::string& code) {
    double sum = 0.0;
    const auto it = jumps.find({sat.toString(), code});
    if (it != jumps.end())
      for (const auto& [time, cycles] : it->second)
        if (!(before[e].time < time - 1e-3)) sum += static_cast<double>(cycles);
    return sum;
  };
  EXPECT_EQ(test::observationDifferences(before, after, shift), "");
  return truth;
}

void expectNothingWritten(const std::string& dir) {
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    ADD_FAILURE() << "bad input left " << entry.path().filename();
}

}  // namespace

TEST(InjectSlipsCommand, ListedSlipsOnNagoya) {
  SLIPGUARD_REQUIRE_SHARED(in, kNagoya);
  const auto epochs = test::readAllEpochs(in);
  ASSERT_GT(epochs.size(), 200u);
  // The first satellite with L1C and L2W at epoch 100: one slip by GPST time, one by index.
  const gnss::SatelliteObservation* sat = nullptr;
  for (const auto& s : epochs[100].satellites)
    if (s.find("L1C") && s.find("L2W")) {
      sat = &s;
      break;
    }
  ASSERT_NE(sat, nullptr);
  const std::string id = sat->sat.toString();
  const std::string dir = test::scratchDir();
  int code = 0;
  const std::string log = inject(in, dir + "/out.obs", dir + "/truth.csv",
                                 "--slips " + epochs[100].time.toString(0) + ":" + id + ":L1C:3,@200:" + id + ":L2W:-5",
                                 &code);
  ASSERT_EQ(code, 0) << log;
  EXPECT_NE(log.find("2 slip events"), std::string::npos) << log;
  const auto truth = expectOutputIsInputPlusTruth(in, dir + "/out.obs", dir + "/truth.csv");
  ASSERT_EQ(truth.size(), 2u);
  EXPECT_EQ(truth[0].time, epochs[100].time);
  EXPECT_EQ(truth[0].sat, id);
  EXPECT_EQ(truth[0].signal, "L1C");
  EXPECT_EQ(truth[0].cycles, 3);
  EXPECT_EQ(truth[1].time, epochs[200].time);
  EXPECT_EQ(truth[1].signal, "L2W");
  EXPECT_EQ(truth[1].cycles, -5);
  // The file did change: its L1C at the last epoch is 3 cycles up.
  const auto after = test::readAllEpochs(dir + "/out.obs");
  const auto* last = epochs.back().find(sat->sat);
  ASSERT_NE(last, nullptr);
  EXPECT_NEAR(after.back().find(sat->sat)->find("L1C")->value - last->find("L1C")->value, 3.0, 1e-6);
}

TEST(InjectSlipsCommand, RandomSlipsOnNagoyaAreFixedBySeed) {
  SLIPGUARD_REQUIRE_SHARED(in, kNagoya);
  const std::string dir = test::scratchDir();
  const std::string how = "--random 40 --seed 11 --max-cycles 10 --both-bands-probability 0.5";
  int code = 0;
  std::string log = inject(in, dir + "/a.obs", dir + "/a.csv", how, &code);
  ASSERT_EQ(code, 0) << log;
  const auto truth = expectOutputIsInputPlusTruth(in, dir + "/a.obs", dir + "/a.csv");
  std::set<std::pair<std::string, std::string>> events;  // (time, satellite)
  std::size_t l1 = 0, l2 = 0;
  for (const auto& s : truth) {
    events.insert({s.time.toString(3), s.sat});
    EXPECT_LE(std::labs(s.cycles), 10);
    l1 += s.signal[1] == '1';
    l2 += s.signal[1] == '2';
  }
  EXPECT_EQ(events.size(), 40u);
  EXPECT_GT(truth.size(), 40u);  // some events slipped both bands
  EXPECT_GT(l1, 0u);
  EXPECT_GT(l2, 0u);
  log = inject(in, dir + "/b.obs", dir + "/b.csv", how, &code);
  ASSERT_EQ(code, 0) << log;
  EXPECT_EQ(test::readFile(dir + "/b.csv"), test::readFile(dir + "/a.csv"));
  log = inject(in, dir + "/c.obs", dir + "/c.csv", "--random 40 --seed 12", &code);
  ASSERT_EQ(code, 0) << log;
  EXPECT_NE(test::readFile(dir + "/c.csv"), test::readFile(dir + "/a.csv"));
}

TEST(InjectSlipsCommand, Rinex2GeonetBecomesRinex3WithTheSlips) {
  SLIPGUARD_REQUIRE_SHARED(in, kGeonet);
  const std::string dir = test::scratchDir();
  int code = 0;
  const std::string log = inject(in, dir + "/out.obs", dir + "/truth.csv",
                                 "--random 15 --seed 3 --signals L1C,L2W --start 796435200 --end 796437000", &code);
  ASSERT_EQ(code, 0) << log;
  EXPECT_EQ(test::readFile(dir + "/out.obs").substr(0, 9), "     3.04");
  const auto truth = expectOutputIsInputPlusTruth(in, dir + "/out.obs", dir + "/truth.csv");
  ASSERT_EQ(truth.size(), 15u);
  for (const auto& s : truth) {
    EXPECT_TRUE(s.signal == "L1C" || s.signal == "L2W") << s.signal;
    EXPECT_GE(s.time.toSeconds(), 796435200.0);
    EXPECT_LE(s.time.toSeconds(), 796437000.0);
  }
}

TEST(InjectSlipsCommand, BadInputFailsNamingTheFileOrOptionAndWritesNothing) {
  SLIPGUARD_REQUIRE_SHARED(nagoya, kNagoya);
  SLIPGUARD_REQUIRE_SHARED(geonet, kGeonet);
  const auto epochs = test::readAllEpochs(nagoya);
  std::set<std::string> inFile;
  for (const auto& e : epochs)
    for (const auto& s : e.satellites) inFile.insert(s.sat.toString());
  std::string absent, awayAtFirstEpoch;
  for (int prn = 1; prn <= 32 && absent.empty(); ++prn) {
    const std::string id = gnss::SatId{gnss::GnssSystem::Gps, prn}.toString();
    if (!inFile.count(id)) absent = id;
  }
  for (const auto& id : inFile)
    if (!epochs[0].find(gnss::SatId::parse(id)) && awayAtFirstEpoch.empty()) awayAtFirstEpoch = id;
  ASSERT_FALSE(absent.empty());
  const std::string present = epochs[0].satellites[0].sat.toString();

  const std::string scratch = test::scratchDir();
  const std::string noPhase = scratch + "/code_only.obs";
  {
    gnss::ObservationHeader header;
    header.types['G'] = {"C1C", "S1C"};
    gnss::RinexObsWriter writer(noPhase, header);
    gnss::ObservationEpoch e;
    e.time = GpsTime(1403252700, 0.0);
    gnss::SatelliteObservation s{gnss::SatId::parse("G05"), {}};
    s.values["C1C"].value = 21000000.0;
    e.satellites.push_back(s);
    writer.write(e);
    writer.close();
  }
  struct Case {
    std::string in, how, message;
    bool namesInput = true;  // false: a command-line error, about options only
  };
  std::vector<Case> cases = {
      {nagoya, "--slips @0:" + absent + ":L1C:2", "--slips: slip '@0:" + absent + ":L1C:2': satellite " + absent +
                                                      " is not in the file"},
      {nagoya, "--slips @0:" + present + ":L9Z:2", "signal L9Z of " + present + " is not in the file"},
      {nagoya, "--slips 1403252718:G05:L1C", "--slips: slip '1403252718:G05:L1C': needs four fields"},
      {nagoya, "--slips @0:G05:L1C:two", "cycles must be a non-zero integer"},
      {nagoya, "--random 40 --seed 1 --signals L9Z", "--random: signal L9Z is not a carrier phase of the file"},
      {geonet, "--random 100000 --seed 1", "--random: asked for 100000 random slips but only"},
      {noPhase, "--random 1 --seed 1", "no carrier-phase observation type"},
      {scratch + "/missing.obs", "--random 1 --seed 1", "missing.obs"},
      {nagoya, "--random 3", "--random requires --seed", false},
      {nagoya, "--slips @0:G05:L1C:1 --random 3 --seed 1", "--slips excludes --random", false},
      {nagoya, "", "give the slips with --slips LIST or --random N --seed S", false},
  };
  if (awayAtFirstEpoch.empty()) {
    ADD_FAILURE() << "every satellite of " << nagoya << " is there at its first epoch: the 'not observed' case needs another";
  } else {
    cases.push_back({nagoya, "--slips @0:" + awayAtFirstEpoch + ":L1C:1", awayAtFirstEpoch + " is not observed at epoch @0"});
  }
  for (const auto& c : cases) {
    const std::string dir = scratch + "/case";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    int code = 0;
    const std::string log = inject(c.in, dir + "/out.obs", dir + "/truth.csv", c.how, &code);
    EXPECT_EQ(code, 1) << c.how << "\n" << log;
    EXPECT_NE(log.find(c.message), std::string::npos) << c.how << ": expected '" << c.message << "' in\n" << log;
    if (c.namesInput) {
      EXPECT_NE(log.find(c.in), std::string::npos) << c.how << ": the message should name " << c.in << "\n" << log;
    }
    expectNothingWritten(dir);
  }
}

TEST(InjectSlipsCommand, HelpDescribesTheListFormat) {
  std::string log;
  ASSERT_EQ(test::runCommand(test::slipguardBinary() + " inject-slips --help", &log), 0) << log;
  for (const char* text : {"--slips", "WHEN:SAT:SIGNAL:CYCLES", "@EPOCH_INDEX", "--random", "--seed", "--max-cycles",
                           "--signals", "--both-bands-probability", "--start", "--end", "--truth-out", "L1C/L2W"})
    EXPECT_NE(log.find(text), std::string::npos) << text << " not in\n" << log;
}
