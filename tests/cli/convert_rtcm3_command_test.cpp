// `slipguard convert rinex-rtcm3`: nagoya_static's rover.obs + base.nav into RTCM 3 (MSM7, the
// ephemerides 1019 / 1020 / 1042 / 1044 / 1045 / 1046, 1005, 1033), decoded by our RTCM 3 decoder
// and by RTKLIB's `convbin -r rtcm3` (an independent decoder; its RINEX read with our reader),
// each compared with the input at MSM7 / ephemeris-field resolution; and RTKLIB's str2str
// re-encoding the ephemerides (an independent encoder), decoded by ours and by convbin.
#include "gnss/ephemeris_compare.h"
#include "gnss/observation_compare.h"
#include "gnss/str2str_run.h"
#include "test_support.h"

#include "slipguard/gnss/rinex_nav.h"
#include "slipguard/gnss/rtcm3_msm.h"
#include "slipguard/gnss/rtcm3_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>

using namespace slipguard;

namespace {

struct Comparison {
  std::size_t values = 0, notSent = 0, notSentSignals = 0, missing = 0, lliDiffer = 0, firstEpochLli = 0, arcOffsetChanges = 0;
  std::map<char, double> worst;
};

// `decoded` against `input`: every input value that MSM7 can carry (a signal ID, GLONASS with a
// channel) must be there, within `tolerance` by kind; carriers up to one integer per arc (the
// encoder's offset, fixed at each slip flag); LLI equal except on a signal's first epoch, which
// the decoder flags.
Comparison compare(const std::vector<gnss::ObservationEpoch>& input, const std::vector<gnss::ObservationEpoch>& decoded,
                   const std::map<int, int>& channels) {
  Comparison c;
  std::map<std::pair<gnss::SatId, std::string>, double> offsets;
  EXPECT_EQ(decoded.size(), input.size());
  for (std::size_t e = 0; e < std::min(input.size(), decoded.size()); ++e) {
    EXPECT_LT(std::abs(decoded[e].time - input[e].time), 1e-6) << e;
    for (const auto& s : input[e].satellites) {
      const gnss::SatelliteObservation* d = decoded[e].find(s.sat);
      for (const auto& [code, v] : s.values) {
        if (!v.valid()) continue;
        const bool mapped = gnss::rtcm3MsmSignalId(s.sat.system, code.substr(1)) != 0 &&
                            (s.sat.system != gnss::GnssSystem::Glonass || code[0] == 'C' || code[0] == 'S' ||
                             channels.count(s.sat.prn));
        if (!mapped) {
          ++c.notSent;
          if (code[0] != 'X') ++c.notSentSignals;  // other than the receiver channel numbers X1
          continue;
        }
        const gnss::ObservationValue* w = d ? d->find(code) : nullptr;
        if (!w) {
          if (c.missing < 5)
            std::cout << "missing " << input[e].time.toCalendarString(1) << " " << s.sat.toString() << " " << code
                      << " " << v.value << "\n";
          ++c.missing;
          continue;
        }
        ++c.values;
        double diff = w->value - v.value;
        if (code[0] == 'L') {
          const auto [it, first] = offsets.try_emplace({s.sat, code}, std::round(diff));
          if (!first && !(w->lli & 1) && std::round(diff) != it->second) ++c.arcOffsetChanges;
          it->second = std::round(diff);
          diff -= it->second;
          if (w->lli != v.lli && first) ++c.firstEpochLli;
          if (w->lli != v.lli && !first && c.lliDiffer++ < 5)
            std::cout << "LLI " << input[e].time.toCalendarString(1) << " " << s.sat.toString() << " " << code
                      << ": decoded " << int(w->lli) << ", input " << int(v.lli) << "\n";
        }
        c.worst[code[0]] = std::max(c.worst[code[0]], std::abs(diff));
      }
    }
  }
  return c;
}

void print(const std::string& what, const Comparison& c) {
  std::cout << "[ measured ] " << what << ": " << c.values << " values, " << c.missing << " missing, " << c.notSent
            << " not sendable (no MSM signal ID / GLONASS channel), LLI differing " << c.lliDiffer
            << " (+ " << c.firstEpochLli << " on a signal's first carrier), arc offset changes without a slip "
            << c.arcOffsetChanges << "; largest |decoded - input|:";
  for (const auto& [k, w] : c.worst) std::cout << " " << k << " " << w;
  std::cout << "\n";
}

}  // namespace

void roundTrip(const std::string& obsPath, const std::string& navPath, const std::string& dir) {
  const std::string rtcm = dir + "/out.rtcm3";
  std::string output;
  ASSERT_EQ(test::runCommand(test::slipguardBinary() + " convert rinex-rtcm3 " + obsPath + " " + navPath + " -o " + rtcm,
                             &output),
            0)
      << output;
  std::cout << output;
  const auto input = test::readAllEpochs(obsPath);
  gnss::RinexObsReader reader(obsPath);
  const gnss::ObservationHeader header = reader.header();

  // Our decoder.
  WarningLog warnings;
  const gnss::Rtcm3Log log = gnss::readRtcm3File(rtcm, GpsTime::fromCalendar(2024, 6, 24, 0, 0, 0), &warnings);
  EXPECT_EQ(warnings.total(), 0u) << warnings.summary();
  EXPECT_EQ(log.stream.badCrcs, 0u);
  Comparison ours = compare(input, log.epochs, header.glonassChannels);
  print("our decoder", ours);
  EXPECT_EQ(ours.notSentSignals, 0u);  // only the X1 channel numbers have no MSM field
  // MSM7 resolution: code 2^-29 ms (0.56 mm) rounded, carrier 2^-31 ms (0.14 mm, 0.0007 L1
  // cycles) rounded, Doppler 0.0001 m/s (0.0005 Hz at L5), C/N0 1/16 dB-Hz rounded.
  EXPECT_LE(ours.worst['C'], 0.5 * std::ldexp(1.0, -29) * 1e-3 * 299792458.0 + 1e-6);
  EXPECT_LT(ours.worst['L'], 0.0005);
  EXPECT_LT(ours.worst['D'], 0.0003);
  EXPECT_LE(ours.worst['S'], 1.0 / 32 + 1e-9);
  EXPECT_EQ(ours.missing, 0u);
  EXPECT_EQ(ours.lliDiffer, 0u);
  EXPECT_EQ(ours.arcOffsetChanges, 0u);
  EXPECT_GT(ours.values, 100000u);
  // 1033: the header's receiver and antenna types.
  EXPECT_EQ(log.header.receiverType, header.receiverType);
  EXPECT_EQ(log.header.antennaType, header.antennaType);
  ASSERT_TRUE(log.antenna.has_value());
  ASSERT_TRUE(log.basePosition.has_value());
  EXPECT_LT((log.basePosition->ecef - header.approxPosition).cwiseAbs().maxCoeff(), 0.5e-4 + 1e-9);
  // 1019: the GPS records of base.nav at the fields' scale factors (relative 1e-9 covers them all).
  const gnss::NavigationData nav = gnss::readRinexNav(navPath);
  std::size_t gpsRecords = 0, matched = 0;
  for (const auto& r : nav.kepler) {
    if (r.sat.system != gnss::GnssSystem::Gps) continue;
    ++gpsRecords;
    for (const auto& o : log.nav.kepler)
      if (o.sat == r.sat && o.toe == r.toe && o.iode == r.iode) {
        ++matched;
        EXPECT_NEAR(o.sqrtA, r.sqrtA, std::ldexp(1.0, -19));
        EXPECT_NEAR(o.e, r.e, std::ldexp(1.0, -33));
        EXPECT_NEAR(o.m0, r.m0, std::ldexp(1.0, -31) * 3.2);
        EXPECT_NEAR(o.af0, r.af0, std::ldexp(1.0, -31));
        EXPECT_NEAR(o.omega0, r.omega0, std::ldexp(1.0, -31) * 3.2);
        EXPECT_EQ(o.toc, r.toc);
        EXPECT_EQ(o.iodc, r.iodc);
      }
  }
  EXPECT_EQ(matched, gpsRecords);
  std::cout << "[ measured ] 1019: " << matched << " of " << gpsRecords << " GPS records\n";

  // RTKLIB's convbin as the independent decoder.
  if (test::runCommand("command -v convbin") != 0) {
    std::cout << "RTKLIB's convbin not on PATH (Debian package rtklib): its decoding not checked\n";
    return;
  }
  ASSERT_EQ(test::runCommand("cd " + dir + " && convbin -r rtcm3 -tr 2024/06/24 08:20:00 -od -os -o " + dir + "/cb.obs -n " +
                             dir + "/cb.nav " + rtcm),
            0);
  const auto viaConvbin = test::readAllEpochs(dir + "/cb.obs");
  Comparison rtklib = compare(input, viaConvbin, header.glonassChannels);
  print("convbin", rtklib);
  // convbin prints RINEX F14.3: 0.0005 more on every kind; RTKLIB keeps the Doppler as a float
  // (24-bit mantissa: 0.0005 Hz at 4 kHz), so 0.001 more there.
  EXPECT_LE(rtklib.worst['C'], 0.5 * std::ldexp(1.0, -29) * 1e-3 * 299792458.0 + 0.0005 + 1e-6);
  EXPECT_LT(rtklib.worst['L'], 0.0005 + 0.0005);
  EXPECT_LE(rtklib.worst['D'], 0.001 + 1e-9);
  EXPECT_LE(rtklib.worst['S'], 1.0 / 32 + 0.0005 + 1e-9);
  EXPECT_EQ(rtklib.missing, 0u);
  EXPECT_EQ(rtklib.arcOffsetChanges, 0u);
  EXPECT_EQ(rtklib.values, ours.values);
}

TEST(ConvertRtcm3Command, NagoyaRoverAndBaseRoundTripThroughOurDecoderAndConvbin) {
  SLIPGUARD_REQUIRE_SHARED(rover, "nagoya_static/rover.obs");
  SLIPGUARD_REQUIRE_SHARED(base, "nagoya_static/base.obs");
  SLIPGUARD_REQUIRE_SHARED(nav, "nagoya_static/base.nav");
  const std::string dir = test::scratchDir();
  std::filesystem::create_directories(dir + "/rover");
  std::filesystem::create_directories(dir + "/base");
  {
    SCOPED_TRACE("rover.obs");
    roundTrip(rover, nav, dir + "/rover");
  }
  {
    SCOPED_TRACE("base.obs");
    roundTrip(base, nav, dir + "/base");
  }
}

TEST(ConvertRtcm3Command, MissingInputFailsCleanly) {
  const std::string dir = test::scratchDir();
  std::string output;
  EXPECT_NE(test::runCommand(test::slipguardBinary() + " convert rinex-rtcm3 /nonexistent/rover.obs -o " + dir +
                                 "/x.rtcm3",
                             &output),
            0);
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.rtcm3"));
}

namespace {

// convbin's RINEX nav of an RTCM 3 file, every ephemeris message kept (-EPHALL: RTKLIB otherwise
// drops a message whose IODE it has, so Galileo F/NAV after I/NAV of one IODnav).
gnss::NavigationData convbinNav(const std::string& rtcm, const std::string& dir, const std::string& name) {
  const std::string nav = dir + "/" + name + ".nav";
  EXPECT_EQ(test::runCommand("cd " + dir + " && convbin -r rtcm3 -ro -EPHALL -tr 2024/06/24 08:20:00 -n " + nav + " " + rtcm),
            0);
  return gnss::readRinexNav(nav);
}

std::map<char, std::size_t> bySystem(const gnss::NavigationData& nav) {
  std::map<char, std::size_t> n;
  for (const auto& e : nav.kepler) ++n[e.sat.systemChar()];
  for (const auto& g : nav.glonass) ++n[g.sat.systemChar()];
  return n;
}

void printCounts(const std::string& what, const gnss::NavigationData& nav) {
  std::cout << "[ measured ] " << what << ":";
  for (const auto& [s, n] : bySystem(nav)) std::cout << " " << s << " " << n;
  std::cout << "\n";
}

}  // namespace

// Every ephemeris of base.nav (GPS, GLONASS, Galileo F/NAV and I/NAV, QZSS, BeiDou) through our
// encoder: our decoder and convbin must both give the input back at the fields' resolution; then
// str2str re-encodes what it decoded of our stream, and our decoder of its bytes must equal
// convbin's decode of the same bytes (to RINEX's 12 printed digits).
TEST(ConvertRtcm3Command, NagoyaEphemeridesRoundTripThroughOurDecoderConvbinAndStr2str) {
  SLIPGUARD_REQUIRE_SHARED(rover, "nagoya_static/rover.obs");
  SLIPGUARD_REQUIRE_SHARED(navPath, "nagoya_static/base.nav");
  const std::string dir = test::scratchDir();
  const std::string rtcm = dir + "/eph.rtcm3";
  std::string output;
  ASSERT_EQ(test::runCommand(test::slipguardBinary() + " convert rinex-rtcm3 " + rover + " " + navPath + " -o " + rtcm,
                             &output),
            0)
      << output;
  const gnss::NavigationData input = gnss::readRinexNav(navPath);
  printCounts("base.nav records", input);
  const GpsTime near = GpsTime::fromCalendar(2024, 6, 24, 8, 20, 0);
  WarningLog warnings;
  const gnss::Rtcm3Log ours = gnss::readRtcm3File(rtcm, near, &warnings);
  EXPECT_EQ(warnings.total(), 0u) << warnings.summary();
  EXPECT_EQ(ours.counts.repeatedEphemerides, 0u);
  EXPECT_EQ(bySystem(ours.nav), bySystem(input));
  using test::EphemerisTolerance;
  const auto k = test::compareKepler(ours.nav.kepler, input.kepler, EphemerisTolerance::AtResolution);
  const auto g = test::compareGlonass(ours.nav.glonass, input.glonass, EphemerisTolerance::AtResolution);
  std::cout << test::describe("our decoder vs base.nav, Kepler", k) << test::describe("our decoder vs base.nav, GLONASS", g);
  EXPECT_EQ(k.compared, input.kepler.size());
  EXPECT_EQ(k.fieldsOutside, 0u);
  EXPECT_EQ(g.compared, input.glonass.size());
  EXPECT_EQ(g.fieldsOutside, 0u);
  // The input holds broadcast values, on the fields' grids: measured within 0.0007 (Kepler) and
  // 0.00003 (GLONASS) of half a scale factor, RINEX's 12 digits.
  EXPECT_LT(k.worstRatio, 0.005);
  EXPECT_LT(g.worstRatio, 0.001);

  if (test::runCommand("command -v convbin") != 0) GTEST_SKIP() << "RTKLIB's convbin not on PATH (Debian package rtklib)";
  const gnss::NavigationData viaConvbin = convbinNav(rtcm, dir, "cb");
  printCounts("convbin's decode", viaConvbin);
  const auto kc = test::compareKepler(viaConvbin.kepler, input.kepler, EphemerisTolerance::AtResolution, true);
  const auto gc = test::compareGlonass(viaConvbin.glonass, input.glonass, EphemerisTolerance::AtResolution, false);
  std::cout << test::describe("convbin vs base.nav, Kepler", kc) << test::describe("convbin vs base.nav, GLONASS", gc);
  EXPECT_EQ(kc.compared, input.kepler.size());
  EXPECT_EQ(kc.fieldsOutside, 0u);
  EXPECT_EQ(gc.compared, input.glonass.size());
  EXPECT_EQ(gc.fieldsOutside, 0u);
  EXPECT_LT(kc.worstRatio, 0.02);  // measured 0.0067: convbin prints 12 digits of its own
  EXPECT_LT(gc.worstRatio, 0.002);

  if (!test::haveStr2str()) GTEST_SKIP() << "RTKLIB's str2str not on PATH (Debian package rtklib)";
  const std::string rtklib = dir + "/rtklib.rtcm3";
  test::str2strToRtcm3("file://" + rtcm + "#rtcm3", rtklib, "1019,1020,1042,1044,1045,1046", dir);
  WarningLog warnings2;
  const gnss::Rtcm3Log fromRtklib = gnss::readRtcm3File(rtklib, near, &warnings2);
  EXPECT_EQ(warnings2.total(), 0u) << warnings2.summary();
  const gnss::NavigationData reference = convbinNav(rtklib, dir, "rtklib");
  printCounts("our decoder of str2str's stream", fromRtklib.nav);
  printCounts("convbin's decode of str2str's stream", reference);
  std::cout << "[ measured ] str2str's stream: " << fromRtklib.counts.ephemerides << " ephemeris messages, "
            << fromRtklib.counts.repeatedEphemerides << " repeats\n";
  const auto ks = test::compareKepler(fromRtklib.nav.kepler, reference.kepler, EphemerisTolerance::SameBits, false, true);
  const auto gs = test::compareGlonass(fromRtklib.nav.glonass, reference.glonass, EphemerisTolerance::SameBits, false);
  std::cout << test::describe("our decoder vs convbin on str2str's stream, Kepler", ks)
            << test::describe("our decoder vs convbin on str2str's stream, GLONASS", gs);
  EXPECT_EQ(ks.compared, reference.kepler.size());
  EXPECT_EQ(ks.fieldsOutside, 0u);
  EXPECT_EQ(gs.compared, reference.glonass.size());
  EXPECT_EQ(gs.fieldsOutside, 0u);
  EXPECT_GE(gs.compared, 19u);
}

// GLONASS carriers need the channel: an obs header without GLONASS SLOT / FRQ # gets it from the
// nav file's GLONASS records, and without a nav file those carriers are not sent.
TEST(ConvertRtcm3Command, GlonassChannelsFromTheNavFileWhenTheHeaderHasNone) {
  SLIPGUARD_REQUIRE_SHARED(rover, "nagoya_static/rover.obs");
  SLIPGUARD_REQUIRE_SHARED(navPath, "nagoya_static/base.nav");
  const std::string dir = test::scratchDir();
  std::istringstream in(test::readFile(rover));
  std::string text, line;
  while (std::getline(in, line))
    if (line.find("GLONASS SLOT / FRQ #") == std::string::npos) text += line + "\n";
  test::writeFile(dir + "/noslot.obs", text);
  const auto glonassCarriers = [&](const std::string& obs, const std::string& nav) {
    const std::string out = dir + "/x.rtcm3";
    std::string output;
    EXPECT_EQ(test::runCommand(test::slipguardBinary() + " convert rinex-rtcm3 " + obs + " " + nav + " -o " + out, &output), 0)
        << output;
    WarningLog warnings;
    warnings.setSink(nullptr);
    const gnss::Rtcm3Log log = gnss::readRtcm3File(out, GpsTime::fromCalendar(2024, 6, 24, 0, 0, 0), &warnings);
    std::size_t n = 0;
    for (const auto& e : log.epochs)
      for (const auto& s : e.satellites)
        if (s.sat.system == gnss::GnssSystem::Glonass)
          for (const auto& [code, v] : s.values) n += code[0] == 'L';
    return n;
  };
  const std::size_t withHeader = glonassCarriers(rover, navPath);
  const std::size_t fromNav = glonassCarriers(dir + "/noslot.obs", navPath);
  const std::size_t none = glonassCarriers(dir + "/noslot.obs", "");
  std::cout << "[ measured ] GLONASS carriers: header channels " << withHeader << ", nav channels " << fromNav
            << ", no channels " << none << "\n";
  EXPECT_EQ(withHeader, 4816u);  // as measured
  EXPECT_EQ(fromNav, withHeader);
  EXPECT_EQ(none, 0u);
}

// An independent encoder's GLONASS MSM4 (1084: no channel in it) after its 1020s: str2str
// re-encodes our stream of rover.obs as "1020,1084"; the carriers our decoder gets through the
// 1020 channels equal the input (up to RTKLIB's integer per arc) at MSM4 resolution (DF401, 2^-29
// ms: 0.28 mm rounded), and without the 1020s they are left out and counted.
TEST(ConvertRtcm3Command, GlonassMsm4FromStr2strUsesThe1020Channels) {
  SLIPGUARD_REQUIRE_SHARED(rover, "nagoya_static/rover.obs");
  SLIPGUARD_REQUIRE_SHARED(navPath, "nagoya_static/base.nav");
  if (!test::haveStr2str()) GTEST_SKIP() << "RTKLIB's str2str not on PATH (Debian package rtklib)";
  const std::string dir = test::scratchDir();
  std::string output;
  ASSERT_EQ(test::runCommand(test::slipguardBinary() + " convert rinex-rtcm3 " + rover + " " + navPath + " -o " + dir +
                                 "/ours.rtcm3",
                             &output),
            0)
      << output;
  const auto input = test::readAllEpochs(rover);
  const auto decode = [&](const std::string& messages, const std::string& name) {
    test::str2strToRtcm3("file://" + dir + "/ours.rtcm3#rtcm3", dir + "/" + name, messages, dir);
    WarningLog warnings;
    warnings.setSink(nullptr);
    return gnss::readRtcm3File(dir + "/" + name, GpsTime::fromCalendar(2024, 6, 24, 0, 0, 0), &warnings);
  };
  const gnss::Rtcm3Log with1020 = decode("1020,1084", "msm4.rtcm3");
  const gnss::Rtcm3Log without = decode("1084", "msm4_only.rtcm3");
  ASSERT_EQ(with1020.epochs.size(), input.size());
  std::size_t carriers = 0, inputCarriers = 0;
  double worst = 0.0;
  for (std::size_t e = 0; e < input.size(); ++e)
    for (const auto& s : input[e].satellites) {
      if (s.sat.system != gnss::GnssSystem::Glonass) continue;
      const gnss::SatelliteObservation* d = with1020.epochs[e].find(s.sat);
      for (const auto& [code, v] : s.values) {
        if (code[0] != 'L' || !v.valid()) continue;
        ++inputCarriers;
        const gnss::ObservationValue* w = d ? d->find(code) : nullptr;
        if (!w) continue;
        ++carriers;
        const double diff = w->value - v.value;
        worst = std::max(worst, std::abs(diff - std::round(diff)));
      }
    }
  std::size_t withoutCarriers = 0;
  for (const auto& e : without.epochs)
    for (const auto& s : e.satellites)
      if (s.sat.system == gnss::GnssSystem::Glonass)
        for (const auto& [code, v] : s.values) withoutCarriers += code[0] == 'L';
  std::cout << "[ measured ] str2str 1020 + 1084: GLONASS carriers " << carriers << " of " << inputCarriers
            << " in rover.obs, worst |difference| after the arc's integer " << worst << " cycles; 1084 alone: "
            << withoutCarriers << " carriers, " << without.counts.droppedWithoutChannel << " left out for want of a channel\n";
  EXPECT_EQ(with1020.nav.glonass.size(), 19u);
  EXPECT_EQ(carriers, inputCarriers);
  EXPECT_LT(worst, 0.5 * std::ldexp(1.0, -29) * 1e-3 * 299792458.0 / 0.1874 + 1e-3);  // G1 wavelength >= 0.1874 m
  EXPECT_EQ(withoutCarriers, 0u);
  EXPECT_EQ(without.counts.droppedWithoutChannel, carriers);
}
