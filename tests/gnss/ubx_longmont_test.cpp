// The UBX decoder on a real u-blox F9P-class log against RTKLIB's RINEX of the same log
// (../shared/data/longmont_walk: gnss_1730.ubx and `convbin -r ubx -od -os -oi -ot -ol`'s
// gnss_1730.obs / .nav): every epoch, satellite and signal at RINEX precision with equal LLI,
// and every GPS ephemeris of the nav file field by field.
#include "observation_compare.h"
#include "test_support.h"

#include "slipguard/gnss/rinex_nav.h"
#include "slipguard/gnss/satellite_position.h"
#include "slipguard/gnss/ubx_reader.h"

#include "slipguard/core/constants.h"
#include "slipguard/core/frames.h"

#include <algorithm>
#include <cstdio>
#include <set>

namespace slipguard::gnss {
namespace {

// A value as RINEX prints it (F14.3), the form the reference file holds.
std::string printed(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

std::set<std::string> validCodes(const SatelliteObservation& s) {
  std::set<std::string> codes;
  for (const auto& [code, v] : s.values)
    if (v.valid()) codes.insert(code);
  return codes;
}

// The signals RTKLIB 2.4.3 b34 maps from RXM-RAWX (its ubx_sig()): GPS L1C/A, L2 CL/CM;
// GLONASS L1/L2 OF; Galileo E1 C/B, E5b I/Q; QZSS L1C/A, L2 CL; BeiDou B1I, B2I; SBAS L1C/A.
// It drops the rest (here GPS L5, Galileo E5a and E6, BeiDou B1C and B2a) without a trace.
bool convbinKeeps(GnssSystem system, const std::string& code) {
  const std::string s = code.substr(1);
  switch (system) {
    case GnssSystem::Gps: return s == "1C" || s == "2L" || s == "2S";
    case GnssSystem::Glonass: return s == "1C" || s == "2C";
    case GnssSystem::Galileo: return s == "1C" || s == "1B" || s == "7I" || s == "7Q";
    case GnssSystem::Qzss: return s == "1C" || s == "2L";
    case GnssSystem::Beidou: return s == "2I" || s == "7I";
    case GnssSystem::Sbas: return s == "1C";
    default: return false;
  }
}

// `epoch` with only what convbin keeps (satellites left without a signal removed); counts
// what was left out.
ObservationEpoch convbinView(const ObservationEpoch& epoch, std::map<std::string, std::size_t>& leftOut) {
  ObservationEpoch kept = epoch;
  kept.satellites.clear();
  for (const auto& s : epoch.satellites) {
    SatelliteObservation k{s.sat, {}};
    for (const auto& [code, v] : s.values) {
      if (convbinKeeps(s.sat.system, code)) k.values[code] = v;
      else ++leftOut[std::string(1, s.sat.systemChar()) + code];
    }
    if (!k.values.empty()) kept.satellites.push_back(k);
  }
  return kept;
}

TEST(UbxLongmont, ObservationsEqualConvbinsRinex) {
  SLIPGUARD_REQUIRE_SHARED(ubx, "longmont_walk/gnss_1730.ubx");
  SLIPGUARD_REQUIRE_SHARED(obs, "longmont_walk/gnss_1730.obs");
  WarningLog warnings;
  const UbxLog log = readUbxFile(ubx, &warnings);
  const auto reference = test::readAllEpochs(obs);
  ASSERT_EQ(log.epochs.size(), reference.size());
  EXPECT_EQ(log.stream.badChecksums, 0u);
  EXPECT_EQ(log.stream.skippedBytes, 136199u);  // the NMEA sentences between the UBX frames
  EXPECT_EQ(warnings.total(), 0u) << warnings.summary();

  std::map<std::string, std::size_t> leftOut;
  std::size_t satelliteEpochs = 0, values = 0, phases = 0, slipFlags = 0, halfCycleFlags = 0, differences = 0;
  for (std::size_t e = 0; e < reference.size(); ++e) {
    const ObservationEpoch ours = convbinView(log.epochs[e], leftOut);
    const auto& ref = reference[e];
    EXPECT_LT(std::abs(ours.time - ref.time), 1e-7) << "epoch " << e;
    ASSERT_EQ(ours.satellites.size(), ref.satellites.size()) << "epoch " << e;
    for (std::size_t s = 0; s < ref.satellites.size(); ++s) {
      const auto& b = ref.satellites[s];
      const SatelliteObservation* found = ours.find(b.sat);
      ASSERT_NE(found, nullptr) << "epoch " << e << " " << b.sat.toString();
      const auto& a = *found;
      ++satelliteEpochs;
      if (validCodes(a) != validCodes(b)) {
        if (++differences < 10) ADD_FAILURE() << "epoch " << e << " " << a.sat.toString() << ": other signals";
        continue;
      }
      for (const std::string& code : validCodes(b)) {
        const ObservationValue& va = a.values.at(code);
        const ObservationValue& vb = b.values.at(code);
        ++values;
        if (printed(va.value) != printed(vb.value) || va.lli != vb.lli) {
          if (++differences < 10)
            ADD_FAILURE() << "epoch " << e << " " << a.sat.toString() << " " << code << ": " << printed(va.value)
                          << " lli " << int(va.lli) << " vs " << printed(vb.value) << " lli " << int(vb.lli);
        }
        if (code[0] == 'L') {
          ++phases;
          slipFlags += va.lli & 1;
          halfCycleFlags += (va.lli & 2) >> 1;
        }
      }
    }
  }
  EXPECT_EQ(differences, 0u);
  // The README quotes these: 536 epochs, 9001 satellite-epochs, 46637 values, 8432 carriers
  // (260 slip and 1118 half-cycle flags).
  EXPECT_EQ(satelliteEpochs, 9001u);
  EXPECT_EQ(values, 46637u);
  EXPECT_EQ(phases, 8432u);
  EXPECT_EQ(slipFlags, 260u);
  EXPECT_EQ(halfCycleFlags, 1118u);
  std::cout << "[ measured ] " << log.epochs.size() << " epochs, " << satelliteEpochs << " satellite-epochs, "
            << values << " values, " << phases << " carrier phases, LLI slip " << slipFlags << ", half-cycle "
            << halfCycleFlags << "; RAWX " << log.counts.rawx << ", SFRBX " << log.counts.sfrbx << " ("
            << log.counts.sfrbxSkipped << " not decoded, " << log.counts.navRejected << " rejected), other "
            << log.counts.other << "\n[ measured ] left out for convbin:";
  for (const auto& [code, n] : leftOut) std::cout << " " << code << "=" << n;
  std::cout << "\n";
  EXPECT_EQ(log.counts.unmappedMeasurements, 0u);
  EXPECT_EQ(log.counts.droppedValues, 0u);
  EXPECT_EQ(log.header.types.at('G'), (std::vector<std::string>{"C1C", "L1C", "D1C", "S1C", "C2L", "L2L", "D2L",
                                                                 "S2L", "C5Q", "L5Q", "D5Q", "S5Q"}));
  EXPECT_EQ(log.header.types.at('E'), (std::vector<std::string>{"C1C", "L1C", "D1C", "S1C", "C5Q", "L5Q", "D5Q",
                                                                 "S5Q", "C6B", "L6B", "D6B", "S6B"}));
  EXPECT_EQ(log.header.types.at('C'),
            (std::vector<std::string>{"C1P", "L1P", "D1P", "S1P", "C5P", "L5P", "D5P", "S5P", "C6I", "L6I", "D6I",
                                      "S6I"}));
  // The only exception to the comparison: signals convbin does not decode at all.
  std::set<std::string> leftOutSignals;
  for (const auto& [code, n] : leftOut) leftOutSignals.insert(code.substr(0, 1) + code.substr(2));
  EXPECT_EQ(leftOutSignals, (std::set<std::string>{"C1P", "C5P", "C6I", "E5Q", "E6B", "G5Q"}));
}

// Relative agreement to the D19.12 field (12 significant digits) of the nav file.
void expectPrinted(double ours, double ref, const std::string& what) {
  EXPECT_LE(std::abs(ours - ref), 5e-12 * std::abs(ref) + 1e-300) << what << ": " << ours << " vs " << ref;
}

TEST(UbxLongmont, GpsEphemeridesEqualConvbinsNav) {
  SLIPGUARD_REQUIRE_SHARED(ubx, "longmont_walk/gnss_1730.ubx");
  SLIPGUARD_REQUIRE_SHARED(navPath, "longmont_walk/gnss_1730.nav");
  const UbxLog log = readUbxFile(ubx);
  const NavigationData reference = readRinexNav(navPath);
  std::size_t compared = 0;
  for (const auto& r : reference.kepler) {
    if (r.sat.system != GnssSystem::Gps && r.sat.system != GnssSystem::Galileo) continue;
    const KeplerEphemeris* found = nullptr;
    for (const auto& o : log.nav.kepler)
      if (o.sat == r.sat && o.iode == r.iode && o.toc == r.toc) found = &o;
    ASSERT_NE(found, nullptr) << "no decoded ephemeris for " << r.sat.toString() << " IODE " << r.iode;
    const KeplerEphemeris& o = *found;
    const std::string id = r.sat.toString() + " ";
    EXPECT_EQ(o.toe, r.toe) << id;
    expectPrinted(o.af0, r.af0, id + "af0");
    expectPrinted(o.af1, r.af1, id + "af1");
    expectPrinted(o.af2, r.af2, id + "af2");
    expectPrinted(o.crs, r.crs, id + "crs");
    expectPrinted(o.deltaN, r.deltaN, id + "deltaN");
    expectPrinted(o.m0, r.m0, id + "m0");
    expectPrinted(o.cuc, r.cuc, id + "cuc");
    expectPrinted(o.e, r.e, id + "e");
    expectPrinted(o.cus, r.cus, id + "cus");
    expectPrinted(o.sqrtA, r.sqrtA, id + "sqrtA");
    expectPrinted(o.toeSeconds, r.toeSeconds, id + "toe");
    expectPrinted(o.cic, r.cic, id + "cic");
    expectPrinted(o.omega0, r.omega0, id + "omega0");
    expectPrinted(o.cis, r.cis, id + "cis");
    expectPrinted(o.i0, r.i0, id + "i0");
    expectPrinted(o.crc, r.crc, id + "crc");
    expectPrinted(o.omega, r.omega, id + "omega");
    expectPrinted(o.omegaDot, r.omegaDot, id + "omegaDot");
    expectPrinted(o.idot, r.idot, id + "idot");
    expectPrinted(o.codesOnL2, r.codesOnL2, id + "codes on L2");
    expectPrinted(o.week, r.week, id + "week");
    expectPrinted(o.l2pFlag, r.l2pFlag, id + "L2P flag");
    expectPrinted(o.accuracy, r.accuracy, id + "accuracy");
    expectPrinted(o.health, r.health, id + "health");
    expectPrinted(o.tgd1, r.tgd1, id + "tgd");
    expectPrinted(o.iodc, r.iodc, id + "iodc");
    expectPrinted(o.transmissionTime, r.transmissionTime, id + "transmission time");
    expectPrinted(o.fitInterval, r.fitInterval, id + "fit interval");
    ++compared;
  }
  std::size_t gps = 0, galileo = 0;
  for (const auto& o : log.nav.kepler) (o.sat.system == GnssSystem::Gps ? gps : galileo)++;
  std::cout << "[ measured ] reference GPS/Galileo records " << compared << "; decoded GPS " << gps << ", Galileo "
            << galileo << "; reference records of other systems not decoded: "
            << reference.kepler.size() + reference.glonass.size() + reference.skippedRecords - compared << "\n";
  EXPECT_EQ(compared, 4u);
  EXPECT_EQ(gps, 4u);  // no GPS record beyond convbin's
}

// convbin's nav file holds no Galileo record from this log (why was not traced in RTKLIB), so
// the Galileo ephemerides decoded here are checked against the
// log's own pseudoranges instead: at the first epoch, from the receiver's RTK position (the
// first line of gnss_1730_sf.pos), C1C - range + c * satellite clock must agree between Galileo
// and GPS to the atmosphere's few metres; one wrong bit in an orbit field is kilometres.
TEST(UbxLongmont, GalileoEphemeridesAgreeWithThePseudoranges) {
  SLIPGUARD_REQUIRE_SHARED(ubx, "longmont_walk/gnss_1730.ubx");
  const UbxLog log = readUbxFile(ubx);
  const Eigen::Vector3d receiver =
      geodeticToEcef({40.0966916 * constants::kDegToRad, -105.1471665 * constants::kDegToRad, 1601.435});
  const ObservationEpoch& epoch = log.epochs.front();
  std::vector<double> gps;
  std::vector<std::pair<std::string, double>> galileo;
  for (const auto& eph : log.nav.kepler) {
    const SatelliteObservation* obs = epoch.find(eph.sat);
    if (!obs || !obs->find("C1C")) continue;
    const double p = obs->find("C1C")->value;
    const GpsTime transmit = epoch.time - p / constants::kSpeedOfLight;
    const SatelliteState st = keplerSatelliteState(eph, transmit);
    // Earth rotation during the flight (Sagnac), then the geometric range.
    const double angle = earthRotationRate(eph.sat.system) * (p / constants::kSpeedOfLight);
    const Eigen::Vector3d sat(std::cos(angle) * st.position.x() + std::sin(angle) * st.position.y(),
                              -std::sin(angle) * st.position.x() + std::cos(angle) * st.position.y(),
                              st.position.z());
    const double residual =
        p - (sat - receiver).norm() + constants::kSpeedOfLight * (st.clockBias - groupDelay(eph, "C1C"));
    if (eph.sat.system == GnssSystem::Gps) gps.push_back(residual);
    else galileo.emplace_back(eph.sat.toString(), residual);
  }
  ASSERT_GE(gps.size(), 4u);
  ASSERT_GE(galileo.size(), 5u);
  std::sort(gps.begin(), gps.end());
  const double clock = gps[gps.size() / 2];  // the receiver clock (m), from GPS
  double worst = 0.0;
  std::cout << "[ measured ] receiver clock " << clock << " m from " << gps.size() << " GPS; GPS spread "
            << gps.back() - gps.front() << " m; Galileo - clock:";
  for (const auto& [sat, r] : galileo) {
    std::cout << " " << sat << " " << r - clock;
    worst = std::max(worst, std::abs(r - clock));
  }
  std::cout << " m\n";
  EXPECT_LT(gps.back() - gps.front(), 30.0);
  EXPECT_LT(worst, 30.0);
}

}  // namespace
}  // namespace slipguard::gnss
