// The RTCM 3 decoder on a real stream from an independent encoder: RTKLIB's str2str turns the
// longmont_walk UBX log (../shared/data/longmont_walk/gnss_1730.ubx) into MSM7 (1077 GPS, 1097
// Galileo), 1019 / 1045 ephemerides and 1005 (the command of the data's SOURCE.txt), run inside
// the test; the decoded observations are compared with our own UBX decode of the same log.
#include "gnss/str2str_run.h"
#include "test_support.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/frames.h"
#include "slipguard/gnss/rinex_nav.h"
#include "slipguard/gnss/rtcm3_reader.h"
#include "slipguard/gnss/ubx_reader.h"

#include "slipguard/core/error.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <random>
#include <sstream>

namespace slipguard::gnss {
namespace {

using test::haveStr2str;

std::vector<std::uint8_t> readBytes(const std::string& path) {
  const std::string text = test::readFile(path);
  return std::vector<std::uint8_t>(text.begin(), text.end());
}

struct FrameSpan {
  std::uint64_t offset;
  std::size_t size;
  int messageNumber;
};
std::vector<FrameSpan> frameSpans(const std::vector<std::uint8_t>& bytes) {
  std::vector<FrameSpan> spans;
  Rtcm3FrameSplitter splitter(
      [&](const Rtcm3Frame& f) { spans.push_back({f.offset, f.payload.size() + 6, f.messageNumber}); });
  splitter.feed(bytes.data(), bytes.size());
  return spans;
}

// Satellite-by-satellite, value-by-value equality of two epochs.
bool sameEpoch(const ObservationEpoch& a, const ObservationEpoch& b) {
  if (a.time != b.time || a.satellites.size() != b.satellites.size()) return false;
  for (std::size_t s = 0; s < a.satellites.size(); ++s) {
    const auto& x = a.satellites[s];
    const auto& y = b.satellites[s];
    if (x.sat != y.sat || x.values.size() != y.values.size()) return false;
    for (const auto& [code, v] : x.values) {
      const ObservationValue* w = y.find(code);
      if (!w || w->value != v.value || w->lli != v.lli) return false;
    }
  }
  return true;
}

const GpsTime kWalkDay = GpsTime::fromCalendar(2025, 8, 28, 12, 0, 0);

// str2str on `ubx` into `dir`/walk.rtcm3, at the data's position (SOURCE.txt's command).
std::string str2strRtcm3(const std::string& ubx, const std::string& dir,
                         const std::string& messages = "1077,1097,1019,1045,1005(10)") {
  const std::string out = dir + "/walk.rtcm3";
  test::str2strToRtcm3("file://" + ubx + "#ubx", out, messages, dir, "-p 40.0966 -105.1472 1601");
  return out;
}

class Rtcm3Longmont : public ::testing::Test {
 protected:
  void SetUp() override {
    ubxPath_ = test::sharedData("longmont_walk/gnss_1730.ubx");
    if (ubxPath_.empty()) GTEST_SKIP() << "shared data 'longmont_walk/gnss_1730.ubx' not found under "
                                       << test::sharedDataDir() << " (set SLIPGUARD_SHARED_DATA)";
    if (!haveStr2str()) GTEST_SKIP() << "RTKLIB's str2str not on PATH (Debian package rtklib)";
    rtcmPath_ = str2strRtcm3(ubxPath_, test::scratchDir());
    ASSERT_TRUE(std::filesystem::exists(rtcmPath_) && std::filesystem::file_size(rtcmPath_) > 0)
        << "str2str wrote nothing to " << rtcmPath_;
  }
  std::string ubxPath_, rtcmPath_;
};

// What both hold must agree at MSM7 resolution (code 2^-29 ms = 0.56 mm, carrier 2^-31 ms =
// 0.14 mm, Doppler 0.0001 m/s, C/N0 1/16 dB-Hz), with two exceptions made by the encoder, both
// in RTKLIB 2.4.3's rtcm3e.c gen_msm_sig(): (1) it subtracts an integer number of cycles from
// each carrier arc (fixed where the arc starts, at a slip), so a carrier equals the UBX one up to
// an integer constant along an arc; (2) it subtracts that offset from an absent carrier too, so a
// cell whose UBX carrier was invalid carries a phase where the UBX decode has none.
TEST_F(Rtcm3Longmont, Msm7ObservationsEqualTheUbxDecode) {
  WarningLog warnings;
  const Rtcm3Log rtcm = readRtcm3File(rtcmPath_, kWalkDay, &warnings);
  const UbxLog ubx = readUbxFile(ubxPath_);
  EXPECT_EQ(rtcm.stream.badCrcs, 0u);
  EXPECT_EQ(rtcm.stream.skippedBytes, 0u);
  EXPECT_EQ(rtcm.counts.malformed, 0u);
  EXPECT_EQ(rtcm.counts.incompleteEpochs, 0u);
  EXPECT_EQ(rtcm.counts.unmappedSignals, 0u);
  EXPECT_EQ(warnings.total(), 0u) << warnings.summary();
  ASSERT_EQ(rtcm.epochs.size(), ubx.epochs.size());

  struct Arc {
    double offset = 0.0;
  };
  std::map<std::pair<SatId, std::string>, Arc> arcs;
  std::size_t satsBoth = 0, values = 0, phases = 0, slips = 0, halfCycles = 0, lliDiffer = 0, arcOffsetChanges = 0;
  std::size_t absentCarriers = 0, otherOnlyRtcm = 0, satsOnlyRtcm = 0;
  double worstTime = 0.0;
  std::map<char, double> worst;  // by observable kind (carrier: after the arc's integer offset)
  std::map<std::string, std::size_t> onlyUbx;
  for (std::size_t e = 0; e < rtcm.epochs.size(); ++e) {
    const ObservationEpoch& r = rtcm.epochs[e];
    const ObservationEpoch& u = ubx.epochs[e];
    worstTime = std::max(worstTime, std::abs(r.time - u.time));
    for (const auto& rs : r.satellites) {
      const SatelliteObservation* us = u.find(rs.sat);
      if (!us) {
        ++satsOnlyRtcm;
        continue;
      }
      ++satsBoth;
      for (const auto& [code, rv] : rs.values) {
        const ObservationValue* uv = us->find(code);
        if (!uv) {
          // Exception (2): a carrier the UBX decode left out as invalid, its code present.
          if (code[0] == 'L' && us->find("C" + code.substr(1))) ++absentCarriers;
          else ++otherOnlyRtcm;
          continue;
        }
        ++values;
        double d = rv.value - uv->value;
        if (code[0] == 'L') {
          ++phases;
          slips += rv.lli & 1;
          halfCycles += (rv.lli & 2) >> 1;
          if (rv.lli != uv->lli) ++lliDiffer;
          // Exception (1): an integer offset per arc, constant until the next slip flag.
          auto [it, first] = arcs.try_emplace({rs.sat, code});
          const double n = std::round(d);
          if (!first && !(rv.lli & 1) && n != it->second.offset) ++arcOffsetChanges;
          it->second.offset = n;
          d -= n;
        }
        worst[code[0]] = std::max(worst[code[0]], std::abs(d));
      }
    }
    for (const auto& us : u.satellites) {
      const SatelliteObservation* rs = r.find(us.sat);
      for (const auto& [code, uv] : us.values)
        if (!rs || !rs->find(code)) ++onlyUbx[std::string(1, us.sat.systemChar()) + code];
    }
  }
  std::cout << "[ measured ] " << rtcm.epochs.size() << " epochs (largest time difference " << worstTime
            << " s); satellite-epochs " << satsBoth << ", values " << values << " (carriers " << phases
            << ": slip flags " << slips << ", half-cycle " << halfCycles << ", LLI differing " << lliDiffer
            << ", arc offset changes without a slip flag " << arcOffsetChanges << "); carriers only in RTCM "
            << absentCarriers << ", other values only in RTCM " << otherOnlyRtcm << ", satellites only in RTCM "
            << satsOnlyRtcm << "\n[ measured ] largest |RTCM - UBX|:";
  for (const auto& [kind, w] : worst) std::cout << " " << kind << " " << w;
  std::cout << "\n[ measured ] only in the UBX decode (str2str sends only GPS and Galileo, and only what RTKLIB's "
               "UBX decoder maps):";
  for (const auto& [code, n] : onlyUbx) std::cout << " " << code << "=" << n;
  std::cout << "\n[ measured ] messages: MSM " << rtcm.counts.msm << ", 1005/1006 " << rtcm.counts.basePositions
            << ", other:";
  for (const auto& [number, n] : rtcm.counts.other) std::cout << " " << number << "=" << n;
  std::cout << "\n";

  // MSM7 resolution, as measured: code 0.28 mm (half of 2^-29 ms), carrier 0.0008 cycles
  // (half of 2^-31 ms at L2 plus the UBX value's own rounding), Doppler 0.00026 Hz, C/N0 exact.
  EXPECT_LT(worstTime, 1e-6);
  EXPECT_LE(worst['C'], 0.5 * std::ldexp(1.0, -29) * 1e-3 * constants::kSpeedOfLight + 1e-6);
  EXPECT_LT(worst['L'], 1e-3);
  EXPECT_LT(worst['D'], 5e-4);
  EXPECT_EQ(worst['S'], 0.0);
  EXPECT_EQ(arcOffsetChanges, 0u);
  EXPECT_EQ(otherOnlyRtcm, 0u);
  EXPECT_EQ(satsOnlyRtcm, 0u);
  // The one LLI difference: G18 L2L at 17:30:45.248, its first carrier after an L2 code-only
  // start: convbin's convention (and ubx_raw_measurements.h's) does not carry a first epoch's
  // flag to a later carrier; the lock time of 0 in the RTCM cell does carry here.
  EXPECT_LE(lliDiffer, 1u);
  EXPECT_EQ(satsBoth, 7422u);
  EXPECT_EQ(values, 40697u);
  EXPECT_EQ(phases, 7325u);
  EXPECT_EQ(absentCarriers, 86u);
  // What str2str sends of the UBX decode: GPS L1C/L2L and Galileo E1 C: no L5, E5a, E6, BeiDou, SBAS.
  // (96 L2 Dopplers str2str did not send, GD2L, are not traced further.)
  for (const auto& [code, n] : onlyUbx) {
    const char system = code[0];
    const std::string band = code.substr(2);
    EXPECT_TRUE(system == 'C' || system == 'S' || band == "5Q" || band == "6B" || code == "GD2L") << code << " " << n;
  }
}

// str2str's 1019 from the log's LNAV subframes against our LNAV decode of the same subframes:
// every field equal (the same broadcast bits), except the transmission time, which 1019 does
// not carry. str2str sends no 1045 / 1046 here: RTKLIB decodes no Galileo ephemeris from this
// log (its nav file has none either, see ubx_longmont_test.cpp).
TEST_F(Rtcm3Longmont, GpsEphemerides1019EqualTheUbxDecode) {
  const Rtcm3Log rtcm = readRtcm3File(rtcmPath_, kWalkDay);
  const UbxLog ubx = readUbxFile(ubxPath_);
  std::size_t compared = 0;
  for (const auto& r : rtcm.nav.kepler) {
    const KeplerEphemeris* found = nullptr;
    for (const auto& o : ubx.nav.kepler)
      if (o.sat == r.sat && o.iode == r.iode) found = &o;
    ASSERT_NE(found, nullptr) << r.sat.toString() << " IODE " << r.iode << " not in the UBX decode";
    const KeplerEphemeris& o = *found;
    const std::string id = r.sat.toString() + " ";
    EXPECT_EQ(r.toe, o.toe) << id;
    EXPECT_EQ(r.toc, o.toc) << id;
    const std::vector<std::pair<const char*, std::pair<double, double>>> fields = {
        {"af0", {r.af0, o.af0}},       {"af1", {r.af1, o.af1}},         {"af2", {r.af2, o.af2}},
        {"crs", {r.crs, o.crs}},       {"deltaN", {r.deltaN, o.deltaN}}, {"m0", {r.m0, o.m0}},
        {"cuc", {r.cuc, o.cuc}},       {"e", {r.e, o.e}},               {"cus", {r.cus, o.cus}},
        {"sqrtA", {r.sqrtA, o.sqrtA}}, {"toe", {r.toeSeconds, o.toeSeconds}}, {"cic", {r.cic, o.cic}},
        {"omega0", {r.omega0, o.omega0}}, {"cis", {r.cis, o.cis}},     {"i0", {r.i0, o.i0}},
        {"crc", {r.crc, o.crc}},       {"omega", {r.omega, o.omega}},   {"omegaDot", {r.omegaDot, o.omegaDot}},
        {"idot", {r.idot, o.idot}},    {"codesOnL2", {r.codesOnL2, o.codesOnL2}}, {"week", {r.week, o.week}},
        {"l2pFlag", {r.l2pFlag, o.l2pFlag}}, {"accuracy", {r.accuracy, o.accuracy}},
        {"health", {r.health, o.health}}, {"tgd", {r.tgd1, o.tgd1}},   {"iodc", {r.iodc, o.iodc}},
        {"fitInterval", {r.fitInterval, o.fitInterval}}};
    for (const auto& [name, v] : fields) EXPECT_EQ(v.first, v.second) << id << name;
    EXPECT_LT(std::abs(r.transmissionTime - o.transmissionTime), 300.0) << id << "(receiver time vs HOW)";
    ++compared;
  }
  std::cout << "[ measured ] 1019 messages " << rtcm.counts.ephemerides << " (" << rtcm.counts.repeatedEphemerides
            << " repeats), distinct " << rtcm.nav.kepler.size() << ", compared " << compared << "; UBX GPS/Galileo "
            << ubx.nav.kepler.size() << "\n";
  EXPECT_EQ(compared, 4u);
  EXPECT_EQ(rtcm.counts.ephemerides, 11u);
}

// str2str's 1042 (BeiDou D1/D2 ephemerides, which our UBX decoder does not decode) against
// convbin's nav file of the same log (RTKLIB's SFRBX decode, written at 12 digits): every
// record that both hold, field by field; toe / toc in GPST (BDT + 14 s).
TEST(Rtcm3LongmontBeidou, Ephemerides1042EqualConvbinsNav) {
  SLIPGUARD_REQUIRE_SHARED(ubx, "longmont_walk/gnss_1730.ubx");
  SLIPGUARD_REQUIRE_SHARED(navPath, "longmont_walk/gnss_1730.nav");
  if (!haveStr2str()) GTEST_SKIP() << "RTKLIB's str2str not on PATH (Debian package rtklib)";
  const std::string rtcmPath = str2strRtcm3(ubx, test::scratchDir(), "1042");
  WarningLog warnings;
  const Rtcm3Log rtcm = readRtcm3File(rtcmPath, kWalkDay, &warnings);
  EXPECT_EQ(warnings.total(), 0u) << warnings.summary();
  const NavigationData reference = readRinexNav(navPath);
  std::size_t compared = 0, referenceBeidou = 0;
  const auto close = [](double a, double b) { return std::abs(a - b) <= 5e-12 * std::abs(b) + 1e-300; };
  for (const auto& r : reference.kepler) {
    if (r.sat.system != GnssSystem::Beidou) continue;
    ++referenceBeidou;
    const KeplerEphemeris* found = nullptr;
    for (const auto& o : rtcm.nav.kepler)
      if (o.sat == r.sat && o.toe == r.toe) found = &o;
    ASSERT_NE(found, nullptr) << r.sat.toString() << " toe " << r.toe.toCalendarString(0) << " not in the 1042s";
    const KeplerEphemeris& o = *found;
    const std::string id = r.sat.toString() + " ";
    EXPECT_EQ(o.toc, r.toc) << id;
    const std::vector<std::pair<const char*, std::pair<double, double>>> fields = {
        {"af0", {o.af0, r.af0}},       {"af1", {o.af1, r.af1}},         {"af2", {o.af2, r.af2}},
        {"aode", {o.iode, r.iode}},    {"crs", {o.crs, r.crs}},         {"deltaN", {o.deltaN, r.deltaN}},
        {"m0", {o.m0, r.m0}},          {"cuc", {o.cuc, r.cuc}},         {"e", {o.e, r.e}},
        {"cus", {o.cus, r.cus}},       {"sqrtA", {o.sqrtA, r.sqrtA}},   {"toe", {o.toeSeconds, r.toeSeconds}},
        {"cic", {o.cic, r.cic}},       {"omega0", {o.omega0, r.omega0}}, {"cis", {o.cis, r.cis}},
        {"i0", {o.i0, r.i0}},          {"crc", {o.crc, r.crc}},         {"omega", {o.omega, r.omega}},
        {"omegaDot", {o.omegaDot, r.omegaDot}}, {"idot", {o.idot, r.idot}}, {"week", {o.week, r.week}},
        {"accuracy", {o.accuracy, r.accuracy}}, {"health", {o.health, r.health}}, {"tgd1", {o.tgd1, r.tgd1}},
        {"tgd2", {o.tgd2, r.tgd2}},    {"aodc", {o.iodc, r.iodc}}};
    for (const auto& [name, v] : fields) EXPECT_TRUE(close(v.first, v.second)) << id << name << ": " << v.first << " vs " << v.second;
    ++compared;
  }
  std::cout << "[ measured ] 1042 messages " << rtcm.counts.ephemerides << ", distinct " << rtcm.nav.kepler.size()
            << "; convbin's BeiDou records " << referenceBeidou << ", compared " << compared << "\n";
  EXPECT_EQ(compared, referenceBeidou);
  EXPECT_GE(compared, 8u);
}

// Bad streams (no crash, each counted with a clear warning, the rest decoded).
TEST(Rtcm3BadInput, RandomBytesAreAClearError) {
  std::mt19937 rng(26);
  std::vector<std::uint8_t> bytes(200000);
  for (auto& b : bytes) b = static_cast<std::uint8_t>(rng());
  // Plenty of preambles with a plausible length so the CRC path runs, not only the scan.
  for (std::size_t i = 0; i + 2 < bytes.size(); i += 97) bytes[i] = 0xD3, bytes[i + 1] = 0x00;
  WarningLog warnings;
  warnings.setSink(nullptr);
  try {
    decodeRtcm3Bytes(bytes, "noise.rtcm3", kWalkDay, &warnings);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), "noise.rtcm3");
    EXPECT_NE(std::string(e.what()).find("no RTCM 3 frame"), std::string::npos) << e.what();
  }
  EXPECT_GT(warnings.count("rtcm3"), 1000u);  // the preambles whose CRC failed
  EXPECT_THROW(decodeRtcm3Bytes({}, "empty.rtcm3", kWalkDay), Error);
  EXPECT_THROW(readRtcm3File("/nonexistent/base.rtcm3", kWalkDay), Error);
}

TEST_F(Rtcm3Longmont, TruncatedLastMessageIsCountedWithItsOffset) {
  const auto clean = readBytes(rtcmPath_);
  const auto spans = frameSpans(clean);
  const Rtcm3Log full = decodeRtcm3Bytes(clean, "walk.rtcm3", kWalkDay);
  // Cut in the middle of the 100th 1077, the first message of its epoch here.
  std::size_t seen = 0, cutFrame = 0;
  for (std::size_t i = 0; i < spans.size(); ++i)
    if (spans[i].messageNumber == 1077 && ++seen == 100) {
      cutFrame = i;
      break;
    }
  ASSERT_GT(cutFrame, 0u);
  const std::uint64_t cutAt = spans[cutFrame].offset + spans[cutFrame].size / 2;
  const std::vector<std::uint8_t> truncated(clean.begin(), clean.begin() + static_cast<std::ptrdiff_t>(cutAt));
  WarningLog warnings;
  std::ostringstream printed;
  warnings.setSink(&printed);
  const Rtcm3Log log = decodeRtcm3Bytes(truncated, "cut.rtcm3", kWalkDay, &warnings);
  EXPECT_EQ(warnings.count("rtcm3"), 1u) << printed.str();
  EXPECT_NE(printed.str().find("cut.rtcm3: byte " + std::to_string(spans[cutFrame].offset) + ": truncated"),
            std::string::npos)
      << printed.str();
  EXPECT_EQ(log.stream.frames, cutFrame);
  ASSERT_EQ(log.epochs.size(), 99u);
  for (std::size_t e = 0; e < log.epochs.size(); ++e) EXPECT_TRUE(sameEpoch(log.epochs[e], full.epochs[e])) << e;
}

TEST_F(Rtcm3Longmont, CrcErrorEveryHundredMessagesIsCountedAndSkipped) {
  auto bytes = readBytes(rtcmPath_);
  const auto spans = frameSpans(bytes);
  const Rtcm3Log full = decodeRtcm3Bytes(bytes, "walk.rtcm3", kWalkDay);
  std::size_t corrupted = 0, lastOfEpoch = 0;
  for (std::size_t i = 99; i < spans.size(); i += 100) {
    bytes[spans[i].offset + 5] ^= 0x10;  // a bit inside the message: its CRC fails
    ++corrupted;
    lastOfEpoch += spans[i].messageNumber == 1097;
  }
  WarningLog warnings;
  warnings.setSink(nullptr);
  const Rtcm3Log log = decodeRtcm3Bytes(bytes, "crc.rtcm3", kWalkDay, &warnings);
  EXPECT_EQ(log.stream.badCrcs, corrupted);
  EXPECT_EQ(log.stream.frames, spans.size() - corrupted);
  // The resynchronisation finds every intact frame: only the corrupted frames' bytes are skipped.
  std::size_t corruptedBytes = 0;
  for (std::size_t i = 99; i < spans.size(); i += 100) corruptedBytes += spans[i].size;
  EXPECT_EQ(log.stream.skippedBytes, corruptedBytes);
  // An epoch whose last MSM (1097, after a 1077 saying more follow) was lost is reported.
  EXPECT_EQ(log.counts.incompleteEpochs, lastOfEpoch);
  ASSERT_EQ(log.epochs.size(), full.epochs.size());
  std::size_t intact = 0;
  // An epoch that lost an MSM has fewer signals; one that did not but follows a lost message may
  // carry a slip flag the lost message held (its lock time dropped since the last one seen).
  std::size_t fewerSignals = 0, carriedSlips = 0, epochsWithCarriedSlips = 0;
  for (std::size_t e = 0; e < log.epochs.size(); ++e) {
    if (sameEpoch(log.epochs[e], full.epochs[e])) {
      ++intact;
      continue;
    }
    std::size_t a = 0, b = 0;
    for (const auto& s : log.epochs[e].satellites) a += s.values.size();
    for (const auto& s : full.epochs[e].satellites) b += s.values.size();
    if (a < b) {
      ++fewerSignals;
      continue;
    }
    // Same signals: the only difference allowed is a slip flag added.
    ++epochsWithCarriedSlips;
    for (const auto& s : log.epochs[e].satellites)
      for (const auto& [code, v] : s.values) {
        const ObservationValue* w = full.epochs[e].find(s.sat)->find(code);
        ASSERT_NE(w, nullptr);
        EXPECT_EQ(v.value, w->value) << e << " " << s.sat.toString() << " " << code;
        if (v.lli != w->lli) {
          EXPECT_EQ(v.lli, w->lli | 1) << e << " " << s.sat.toString() << " " << code;
          ++carriedSlips;
        }
      }
  }
  std::size_t msmCorrupted = 0;
  for (std::size_t i = 99; i < spans.size(); i += 100) msmCorrupted += spans[i].messageNumber != 1019;
  EXPECT_EQ(fewerSignals, msmCorrupted);
  EXPECT_EQ(intact + fewerSignals + epochsWithCarriedSlips, full.epochs.size());
  EXPECT_LE(epochsWithCarriedSlips, msmCorrupted);
  EXPECT_GE(carriedSlips, epochsWithCarriedSlips);
  std::cout << "[ measured ] " << spans.size() << " frames, " << corrupted << " corrupted (" << msmCorrupted
            << " MSM, " << lastOfEpoch << " the last of an epoch); " << intact << " of " << full.epochs.size()
            << " epochs intact, " << fewerSignals << " with fewer signals, " << carriedSlips
            << " slip flags carried to the next epoch; warnings " << warnings.count("rtcm3") << "\n";
  EXPECT_EQ(warnings.count("rtcm3"), corrupted + lastOfEpoch);
}

TEST_F(Rtcm3Longmont, AnyChunkingGivesTheSameDecoding) {
  const auto bytes = readBytes(rtcmPath_);
  const Rtcm3Log whole = decodeRtcm3Bytes(bytes, "walk.rtcm3", kWalkDay);
  std::mt19937 rng(3);
  Rtcm3Decoder decoder("walk.rtcm3", kWalkDay);
  for (std::size_t i = 0; i < bytes.size();) {
    const std::size_t n = std::min<std::size_t>(1 + rng() % 700, bytes.size() - i);
    decoder.feed(bytes.data() + i, n);
    i += n;
  }
  decoder.finish();
  ASSERT_EQ(decoder.log().epochs.size(), whole.epochs.size());
  for (std::size_t e = 0; e < whole.epochs.size(); ++e)
    EXPECT_TRUE(sameEpoch(decoder.log().epochs[e], whole.epochs[e])) << e;
  EXPECT_EQ(decoder.log().nav.kepler.size(), whole.nav.kepler.size());
}

}  // namespace
}  // namespace slipguard::gnss
