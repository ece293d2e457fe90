// The RTCM 3 ephemeris messages (rtcm3_ephemeris.h): decode(encode(x)) equals x to half of each
// field's scale factor, message lengths from the standard's tables, a 1020 laid out by hand,
// the GLONASS channel of a 1020 serving a later MSM, and bad payloads (short, out of range).
#include "slipguard/gnss/rtcm3_encoder.h"
#include "slipguard/gnss/rtcm3_ephemeris.h"
#include "slipguard/gnss/rtcm3_frame.h"
#include "slipguard/gnss/rtcm3_reader.h"

#include "src/gnss/rtcm3_bits.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace slipguard::gnss {
namespace {

constexpr double kPi = 3.1415926535898;
const GpsTime kNear = GpsTime::fromCalendar(2024, 6, 24, 8, 20, 0.0);  // Monday
const int kWeek = kNear.week();

// A Kepler ephemeris with plausible values off every field's grid (so rounding is exercised).
KeplerEphemeris kepler(GnssSystem system, int prn) {
  KeplerEphemeris e;
  e.sat = {system, prn};
  const bool beidou = system == GnssSystem::Beidou;
  e.toeSeconds = system == GnssSystem::Galileo ? 115200.0 : (beidou ? 115200.0 - 8.0 : 115200.0);
  e.week = beidou ? kWeek - kBdtWeekOffset : kWeek;
  e.toc = GpsTime::fromWeekSow(kWeek, 115200.0) + (beidou ? 6.0 : 0.0);  // BDT 115192 + 14 s
  e.toe = e.toc;
  e.af0 = -4.2882608e-4, e.af1 = -9.16600129e-12, e.af2 = system == GnssSystem::Galileo ? 0.0 : 1.1e-18;
  e.iode = system == GnssSystem::Galileo ? 65 : (beidou ? 1 : 129);
  e.crs = -133.15625123, e.deltaN = 2.71261299e-9, e.m0 = 1.45051443;
  e.cuc = -6.21005892e-6, e.e = 3.25467553e-4, e.cus = 1.12466514e-5, e.sqrtA = 5440.63668251;
  e.cic = -1.8626451e-9, e.omega0 = -2.6261368974, e.cis = 2.98023223e-8;
  e.i0 = 0.9789, e.crc = 180.71875012, e.omega = -1.71837808, e.omegaDot = -5.52058709e-9, e.idot = 3.4e-10;
  e.accuracy = system == GnssSystem::Galileo ? 3.12 : 2.0;  // URA index 0, SISA index 107
  e.tgd1 = -5.587935e-9;
  if (beidou || system == GnssSystem::Galileo) e.tgd2 = -6.05e-9;
  if (system == GnssSystem::Gps || system == GnssSystem::Qzss) e.iodc = 897, e.codesOnL2 = 1, e.fitInterval = 0;
  if (beidou) e.iodc = 1, e.health = 0;
  if (system == GnssSystem::Qzss) e.health = 1;
  if (system == GnssSystem::Galileo) e.galileoNav = GalileoNavType::INav, e.codesOnL2 = 517, e.health = 0;
  return e;
}

// |decoded - input| <= half the field's resolution, for each value field.
void expectRoundTrip(const KeplerEphemeris& in, int exponentHarmonic = -29, int exponentRadial = -5) {
  std::string problem;
  const std::vector<std::uint8_t> message = encodeRtcm3KeplerEphemeris(in, &problem);
  ASSERT_FALSE(message.empty()) << problem;
  KeplerEphemeris out;
  ASSERT_TRUE(decodeRtcm3KeplerEphemeris(message, kNear, out, problem)) << problem;
  const std::string id = in.sat.toString() + " ";
  EXPECT_EQ(out.sat, in.sat);
  EXPECT_EQ(out.toe, in.toe) << id;
  EXPECT_EQ(out.toc, in.toc) << id;
  EXPECT_EQ(out.week, in.week) << id;
  EXPECT_EQ(out.iode, in.iode) << id;
  EXPECT_EQ(out.iodc, in.iodc) << id;
  EXPECT_EQ(out.health, in.health) << id;
  EXPECT_EQ(out.accuracy, in.accuracy) << id;
  EXPECT_EQ(out.codesOnL2, in.codesOnL2) << id;
  EXPECT_EQ(out.galileoNav, in.galileoNav) << id;
  const double h = 0.5 + 1e-9;
  const auto lsb = [](int exponent) { return std::ldexp(1.0, exponent); };
  const bool beidou = in.sat.system == GnssSystem::Beidou, galileo = in.sat.system == GnssSystem::Galileo;
  EXPECT_NEAR(out.af0, in.af0, h * lsb(galileo ? -34 : beidou ? -33 : -31)) << id;
  EXPECT_NEAR(out.af1, in.af1, h * lsb(galileo ? -46 : beidou ? -50 : -43)) << id;
  EXPECT_NEAR(out.af2, in.af2, h * lsb(galileo ? -59 : beidou ? -66 : -55)) << id;
  EXPECT_NEAR(out.crs, in.crs, h * lsb(exponentRadial)) << id;
  EXPECT_NEAR(out.crc, in.crc, h * lsb(exponentRadial)) << id;
  for (auto [a, b] : {std::pair{out.cuc, in.cuc}, {out.cus, in.cus}, {out.cic, in.cic}, {out.cis, in.cis}})
    EXPECT_NEAR(a, b, h * lsb(exponentHarmonic)) << id;
  for (auto [a, b] : {std::pair{out.m0, in.m0}, {out.omega0, in.omega0}, {out.i0, in.i0}, {out.omega, in.omega}})
    EXPECT_NEAR(a, b, h * lsb(-31) * kPi) << id;
  for (auto [a, b] : {std::pair{out.deltaN, in.deltaN}, {out.omegaDot, in.omegaDot}, {out.idot, in.idot}})
    EXPECT_NEAR(a, b, h * lsb(-43) * kPi) << id;
  EXPECT_NEAR(out.e, in.e, h * lsb(-33)) << id;
  EXPECT_NEAR(out.sqrtA, in.sqrtA, h * lsb(-19)) << id;
  EXPECT_NEAR(out.tgd1, in.tgd1, h * (beidou ? 1e-10 : lsb(galileo ? -32 : -31))) << id;
  EXPECT_NEAR(out.tgd2, in.tgd2, h * (beidou ? 1e-10 : lsb(-32))) << id;
  // Decoding and re-encoding gives the same bytes.
  EXPECT_EQ(encodeRtcm3KeplerEphemeris(out), message) << id;
}

TEST(Rtcm3Ephemeris, KeplerMessagesRoundTripAtTheirResolution) {
  expectRoundTrip(kepler(GnssSystem::Gps, 7));
  expectRoundTrip(kepler(GnssSystem::Qzss, 2));
  expectRoundTrip(kepler(GnssSystem::Beidou, 21), -31, -6);
  KeplerEphemeris inav = kepler(GnssSystem::Galileo, 4);
  inav.health = 0x1C7 & 0x145;  // E5b HS 2, E5b DVS 1, E1 HS 2, E1 DVS 1: bits 8, 6, 2, 0
  expectRoundTrip(inav);
  KeplerEphemeris fnav = kepler(GnssSystem::Galileo, 36);
  fnav.galileoNav = GalileoNavType::FNav, fnav.codesOnL2 = 258, fnav.tgd2 = 0.0, fnav.health = 0x28;  // E5a HS 2, DVS
  expectRoundTrip(fnav);
}

TEST(Rtcm3Ephemeris, MessageNumbersAndLengthsFromTheTables) {
  // Payload bits: 1019 488, 1042 511, 1044 485, 1045 496, 1046 504, 1020 360.
  const std::vector<std::pair<KeplerEphemeris, std::pair<int, std::size_t>>> cases = {
      {kepler(GnssSystem::Gps, 1), {1019, 61}},     {kepler(GnssSystem::Beidou, 1), {1042, 64}},
      {kepler(GnssSystem::Qzss, 1), {1044, 61}},    {kepler(GnssSystem::Galileo, 1), {1046, 63}}};
  for (const auto& [e, expected] : cases) {
    const auto m = encodeRtcm3KeplerEphemeris(e);
    ASSERT_EQ(m.size(), expected.second) << e.sat.toString();
    EXPECT_EQ((m[0] << 4) | (m[1] >> 4), expected.first);
    EXPECT_TRUE(isRtcm3KeplerEphemeris(expected.first));
  }
  KeplerEphemeris f = kepler(GnssSystem::Galileo, 1);
  f.galileoNav = GalileoNavType::FNav;
  EXPECT_EQ(encodeRtcm3KeplerEphemeris(f).size(), 62u);
  EXPECT_FALSE(isRtcm3KeplerEphemeris(1020));
}

TEST(Rtcm3Ephemeris, ValuesOutsideAFieldAreNotSent) {
  std::string problem;
  KeplerEphemeris e = kepler(GnssSystem::Gps, 3);
  e.crs = 1100.0;  // 16 bits at 2^-5 m: +-1024 m
  EXPECT_TRUE(encodeRtcm3KeplerEphemeris(e, &problem).empty());
  EXPECT_NE(problem.find("G03"), std::string::npos) << problem;
  e = kepler(GnssSystem::Galileo, 3);
  e.galileoNav = GalileoNavType::None;
  EXPECT_TRUE(encodeRtcm3KeplerEphemeris(e, &problem).empty());
  e = kepler(GnssSystem::Qzss, 11);  // 1044 carries QZSS 1-10
  EXPECT_TRUE(encodeRtcm3KeplerEphemeris(e, &problem).empty());
  e = kepler(GnssSystem::Gps, 3);
  e.sqrtA = std::nan("");
  EXPECT_TRUE(encodeRtcm3KeplerEphemeris(e, &problem).empty());
}

TEST(Rtcm3Ephemeris, TruncatedPayloadsAreRejected) {
  std::vector<std::vector<std::uint8_t>> messages;
  for (GnssSystem s : {GnssSystem::Gps, GnssSystem::Beidou, GnssSystem::Qzss, GnssSystem::Galileo})
    messages.push_back(encodeRtcm3KeplerEphemeris(kepler(s, 1)));
  for (auto m : messages) {
    m.pop_back();
    KeplerEphemeris e;
    std::string problem;
    EXPECT_FALSE(decodeRtcm3KeplerEphemeris(m, kNear, e, problem));
    EXPECT_NE(problem.find("too short"), std::string::npos) << problem;
  }
  // PRN 0 in a 1019.
  auto m = messages[0];
  m[1] &= 0xF0, m[2] &= 0x3F;
  KeplerEphemeris e;
  std::string problem;
  EXPECT_FALSE(decodeRtcm3KeplerEphemeris(m, kNear, e, problem));
  EXPECT_NE(problem.find("satellite 0"), std::string::npos) << problem;
  // A 1019 toc of 65535 x 16 s, beyond the week (as a fuzzed message had).
  m = messages[0];
  m[7] = 0xFF, m[8] = 0xFF;  // DF081: bits 56-71
  EXPECT_FALSE(decodeRtcm3KeplerEphemeris(m, kNear, e, problem));
  EXPECT_NE(problem.find("beyond the week"), std::string::npos) << problem;
}

GlonassEphemeris glonass() {
  GlonassEphemeris g;
  g.sat = {GnssSystem::Glonass, 1};
  g.toe = GpsTime::fromCalendar(2024, 6, 24, 8, 15, 18.0);  // 08:15:00 UTC, 11:15 Moscow: tb 45
  g.minusTauN = 8.934084326029e-05, g.gammaN = 9.094947017729e-13, g.messageFrameTime = 115200.0;  // Monday 08:00 UTC
  g.position = {-13736887.69531, -3309238.28125, 21242412.59766};
  g.velocity = {-1554.378509521, -2458.472251892, -1386.628150940};
  g.acceleration = {9.313225746155e-07, 1.862645149231e-06, -1.862645149231e-06};
  g.frequencyChannel = 1, g.health = 0, g.ageOfInformation = 3;
  return g;
}

TEST(Rtcm3Ephemeris, GlonassRoundTripAndFieldsLaidOutByHand) {
  const GlonassEphemeris in = glonass();
  std::string problem;
  const auto m = encodeRtcm3GlonassEphemeris(in, &problem);
  ASSERT_EQ(m.size(), 45u) << problem;
  detail::BitReader r(m);
  EXPECT_EQ(r.u(12), 1020u);
  EXPECT_EQ(r.u(6), 1u);        // DF038 slot
  EXPECT_EQ(r.u(5), 8u);        // DF040 channel + 7
  r.skip(4);
  EXPECT_EQ(r.u(5), 11u);       // tk 11:00:00 Moscow
  EXPECT_EQ(r.u(6), 0u);
  EXPECT_EQ(r.u(1), 0u);
  EXPECT_EQ(r.u(1), 0u);        // DF108
  EXPECT_EQ(r.u(1), 1u);        // DF109: tb odd
  EXPECT_EQ(r.u(7), 45u);       // DF110
  EXPECT_EQ(r.sm(24), -std::llround(1.554378509521 / std::ldexp(1.0, -20)));  // DF111 x velocity, km/s
  GlonassEphemeris out;
  ASSERT_TRUE(decodeRtcm3GlonassEphemeris(m, kNear, out, problem)) << problem;
  EXPECT_EQ(out.sat, in.sat);
  EXPECT_EQ(out.toe, in.toe);
  EXPECT_EQ(out.messageFrameTime, in.messageFrameTime);
  EXPECT_EQ(out.frequencyChannel, 1);
  EXPECT_EQ(out.ageOfInformation, 3.0);
  EXPECT_NEAR(out.minusTauN, in.minusTauN, 0.5 * std::ldexp(1.0, -30));
  EXPECT_NEAR(out.gammaN, in.gammaN, 0.5 * std::ldexp(1.0, -40));
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(out.position[i], in.position[i], 0.5 * std::ldexp(1.0, -11) * 1e3);
    EXPECT_NEAR(out.velocity[i], in.velocity[i], 0.5 * std::ldexp(1.0, -20) * 1e3);
    EXPECT_NEAR(out.acceleration[i], in.acceleration[i], 0.5 * std::ldexp(1.0, -30) * 1e3);
  }
  EXPECT_EQ(encodeRtcm3GlonassEphemeris(out), m);
  // Seen 11 h later the same message keeps its day; 13 h later it moves to the next day's 08:15.
  ASSERT_TRUE(decodeRtcm3GlonassEphemeris(m, in.toe + 11 * 3600.0, out, problem));
  EXPECT_EQ(out.toe, in.toe);
  ASSERT_TRUE(decodeRtcm3GlonassEphemeris(m, in.toe + 13 * 3600.0, out, problem));
  EXPECT_EQ(out.toe, in.toe + 86400.0);
}

TEST(Rtcm3Ephemeris, GlonassBadInput) {
  std::string problem;
  GlonassEphemeris g = glonass();
  g.toe = g.toe + 60.0;  // not a quarter hour
  EXPECT_TRUE(encodeRtcm3GlonassEphemeris(g, &problem).empty());
  g = glonass();
  g.position.x() = 7e7;  // beyond 27 bits at 2^-11 km
  EXPECT_TRUE(encodeRtcm3GlonassEphemeris(g, &problem).empty());
  auto m = encodeRtcm3GlonassEphemeris(glonass());
  m.resize(44);
  GlonassEphemeris out;
  EXPECT_FALSE(decodeRtcm3GlonassEphemeris(m, kNear, out, problem));
  EXPECT_NE(problem.find("too short"), std::string::npos) << problem;
  m = encodeRtcm3GlonassEphemeris(glonass());
  m[1] &= 0xF0, m[2] &= 0x3F;  // slot 0
  EXPECT_FALSE(decodeRtcm3GlonassEphemeris(m, kNear, out, problem));
}

// A stream of ephemeris messages with a truncated 1046, a 1020 of the wrong length, a repeated
// 1019 and a 1020 repeated in a later frame: the bad ones counted with their byte offsets, the
// repeats counted, the rest kept.
TEST(Rtcm3Ephemeris, StreamWithBadAndRepeatedMessages) {
  KeplerEphemeris fnav = kepler(GnssSystem::Galileo, 5);
  fnav.galileoNav = GalileoNavType::FNav, fnav.codesOnL2 = 258;
  auto inavShort = encodeRtcm3KeplerEphemeris(kepler(GnssSystem::Galileo, 5));
  inavShort.resize(40);
  auto gloShort = encodeRtcm3GlonassEphemeris(glonass());
  gloShort.resize(30);
  GlonassEphemeris laterFrame = glonass();
  laterFrame.messageFrameTime += 30.0;  // the same state broadcast in the next frame
  const std::vector<std::vector<std::uint8_t>> messages = {
      encodeRtcm3KeplerEphemeris(kepler(GnssSystem::Gps, 9)), encodeRtcm3KeplerEphemeris(fnav), inavShort,
      gloShort, encodeRtcm3GlonassEphemeris(glonass()), encodeRtcm3KeplerEphemeris(kepler(GnssSystem::Gps, 9)),
      encodeRtcm3KeplerEphemeris(kepler(GnssSystem::Qzss, 3)), encodeRtcm3GlonassEphemeris(laterFrame)};
  std::vector<std::uint8_t> stream;
  std::vector<std::size_t> offsets;
  for (const auto& m : messages) {
    offsets.push_back(stream.size());
    const auto f = makeRtcm3Frame(m);
    stream.insert(stream.end(), f.begin(), f.end());
  }
  WarningLog warnings;
  std::ostringstream printed;
  warnings.setSink(&printed);
  const Rtcm3Log log = decodeRtcm3Bytes(stream, "eph.rtcm3", kNear, &warnings);
  EXPECT_EQ(log.counts.ephemerides, 6u);
  EXPECT_EQ(log.counts.repeatedEphemerides, 2u);
  EXPECT_EQ(log.counts.malformed, 2u);
  ASSERT_EQ(log.nav.kepler.size(), 3u);  // G09, E05 F/NAV, J03
  EXPECT_EQ(log.nav.kepler[1].galileoNav, GalileoNavType::FNav);
  EXPECT_EQ(log.nav.glonass.size(), 1u);
  EXPECT_EQ(warnings.count("rtcm3"), 2u);
  EXPECT_NE(printed.str().find("byte " + std::to_string(offsets[2]) + ": 1046 of 40 bytes is too short (63 needed)"),
            std::string::npos)
      << printed.str();
  EXPECT_NE(printed.str().find("byte " + std::to_string(offsets[3]) + ": 1020 of 30 bytes is too short"),
            std::string::npos)
      << printed.str();
}

// An MSM7 of R01 whose extended satellite information says "channel unknown" (15): its carrier
// is kept only when a 1020 gave the channel first.
TEST(Rtcm3Ephemeris, GlonassChannelFrom1020ServesTheMsm) {
  ObservationEpoch epoch;
  epoch.time = kNear;
  SatelliteObservation s;
  s.sat = {GnssSystem::Glonass, 1};
  s.values["C1C"] = {21000000.123, 0, 0};
  s.values["L1C"] = {112345678.25, 0, 0};
  epoch.satellites.push_back(s);
  Rtcm3MsmEncoder encoder(0, {{1, 1}});
  auto msm = encoder.encode(epoch);
  ASSERT_EQ(msm.size(), 1u);
  // Extended info of the one satellite: bits 169 + 1 (one cell) + 8 (DF397) = 178..181.
  for (int bit = 178; bit < 182; ++bit) msm[0][bit / 8] |= static_cast<std::uint8_t>(0x80u >> (bit % 8));
  const auto run = [&](bool with1020) {
    std::vector<std::uint8_t> stream;
    if (with1020) stream = makeRtcm3Frame(encodeRtcm3GlonassEphemeris(glonass()));
    const auto f = makeRtcm3Frame(msm[0]);
    stream.insert(stream.end(), f.begin(), f.end());
    WarningLog warnings;
    warnings.setSink(nullptr);
    return decodeRtcm3Bytes(stream, "glo.rtcm3", kNear, &warnings);
  };
  const Rtcm3Log without = run(false), with = run(true);
  ASSERT_EQ(without.epochs.size(), 1u);
  EXPECT_EQ(without.epochs[0].satellites[0].find("L1C"), nullptr);
  EXPECT_EQ(without.counts.droppedWithoutChannel, 1u);
  ASSERT_EQ(with.epochs.size(), 1u);
  const ObservationValue* l = with.epochs[0].satellites[0].find("L1C");
  ASSERT_NE(l, nullptr);
  // The encoder's per-arc integer aside (rtcm3_encoder.h), the carrier at MSM7 resolution.
  const double d = l->value - 112345678.25;
  EXPECT_NEAR(d, std::round(d), 1e-3);
  EXPECT_EQ(with.nav.glonass.size(), 1u);
  EXPECT_EQ(with.header.glonassChannels.at(1), 1);
}

}  // namespace
}  // namespace slipguard::gnss
