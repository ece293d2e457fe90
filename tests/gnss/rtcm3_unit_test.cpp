// RTCM 3 building blocks on values worked out from the standard: the CRC-24Q check value, the
// lock-time indicator tables, MSM epoch times of each system, signal IDs, and 1005 / 1006.
#include "slipguard/gnss/galileo_inav.h"
#include "slipguard/gnss/rtcm3_frame.h"
#include "slipguard/gnss/rtcm3_msm.h"
#include "slipguard/gnss/rtcm3_reader.h"

#include "src/gnss/rtcm3_bits.h"

#include <gtest/gtest.h>

#include <string>

namespace slipguard::gnss {
namespace {

TEST(Rtcm3Crc, CheckValueAndTheBitwiseGalileoCrc) {
  // CRC-24Q is the catalogue's CRC-24/LTE-A (poly 0x864CFB, init 0, no reflection): check value
  // of "123456789" 0xCDE703.
  const std::string text = "123456789";
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(text.data());
  EXPECT_EQ(rtcm3Crc24q(bytes, text.size()), 0xCDE703u);
  // The same CRC as galileo_inav.h's, which takes one bit per byte.
  std::vector<std::uint8_t> bits;
  for (char c : text)
    for (int b = 7; b >= 0; --b) bits.push_back((static_cast<std::uint8_t>(c) >> b) & 1u);
  EXPECT_EQ(crc24q(bits.data(), bits.size()), 0xCDE703u);
}

TEST(Rtcm3Frame, SplitsChunkedFramesAndResynchronisesAfterACrcError) {
  const std::vector<std::uint8_t> a = {0x3E, 0xD0, 0x01, 0x02}, b = {0x3E, 0xE0, 0xAA};
  std::vector<std::uint8_t> stream = {0x00, 0xD3};  // noise, including a false preamble
  const auto fa = makeRtcm3Frame(a), fb = makeRtcm3Frame(b);
  stream.insert(stream.end(), fa.begin(), fa.end());
  auto bad = fb;
  bad[4] ^= 0x01;  // a CRC error
  stream.insert(stream.end(), bad.begin(), bad.end());
  stream.insert(stream.end(), fb.begin(), fb.end());
  std::vector<Rtcm3Frame> frames;
  std::vector<std::uint64_t> errors;
  Rtcm3FrameSplitter splitter([&](const Rtcm3Frame& f) { frames.push_back(f); },
                              [&](std::uint64_t offset) { errors.push_back(offset); });
  for (std::size_t i = 0; i < stream.size(); i += 3) splitter.feed(stream.data() + i, std::min<std::size_t>(3, stream.size() - i));
  splitter.finish();
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].messageNumber, 0x3ED);  // 1005
  EXPECT_EQ(frames[0].payload, a);
  EXPECT_EQ(frames[0].offset, 2u);
  EXPECT_EQ(frames[1].messageNumber, 0x3EE);
  EXPECT_EQ(frames[1].offset, 2u + fa.size() + bad.size());
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], 2u + fa.size());
  EXPECT_EQ(splitter.stats().badCrcs, 1u);
  EXPECT_EQ(splitter.stats().skippedBytes, 2u + bad.size());
  EXPECT_EQ(splitter.stats().bytes, stream.size());
}

TEST(Rtcm3Msm, LockTimeIndicators) {
  // DF402 (table 3.5-74): 0 -> 0, i -> 2^(i+4) ms.
  EXPECT_EQ(rtcm3LockTimeMs(0, false), 0);
  EXPECT_EQ(rtcm3LockTimeMs(1, false), 32);
  EXPECT_EQ(rtcm3LockTimeMs(15, false), 524288);
  // DF407 (table 3.5-75): the first value of each segment and the last defined one.
  EXPECT_EQ(rtcm3LockTimeMs(63, true), 63);
  EXPECT_EQ(rtcm3LockTimeMs(64, true), 64);
  EXPECT_EQ(rtcm3LockTimeMs(95, true), 2 * 95 - 64);
  EXPECT_EQ(rtcm3LockTimeMs(96, true), 128);
  EXPECT_EQ(rtcm3LockTimeMs(200, true), 32 * 200 - 5120);
  EXPECT_EQ(rtcm3LockTimeMs(703, true), 1048576LL * 703 - 671088640);
  EXPECT_EQ(rtcm3LockTimeMs(704, true), 67108864);
  EXPECT_EQ(rtcm3LockTimeMs(705, true), -1);
}

TEST(Rtcm3Msm, EpochTimesOfEachSystem) {
  // Thursday 2025-08-28 17:30:39 GPST; GPS - UTC 18 s.
  const GpsTime t = GpsTime::fromCalendar(2025, 8, 28, 17, 30, 39.25);
  const GpsTime approx = t + 3 * 86400.0;  // within half a week
  const auto towMs = static_cast<std::uint32_t>(std::lround(t.secondsOfWeek() * 1e3));
  EXPECT_EQ(rtcm3MsmEpochTime(GnssSystem::Gps, towMs, approx), t);
  EXPECT_EQ(rtcm3MsmEpochTime(GnssSystem::Galileo, towMs, approx), t);
  EXPECT_EQ(rtcm3MsmEpochTime(GnssSystem::Beidou, towMs - 14000, approx), t);
  // GLONASS: UTC 17:30:21.25, Moscow (UTC + 3 h) 20:30:21.25 on Thursday (day 4).
  const std::uint32_t glo = (4u << 27) | static_cast<std::uint32_t>((20 * 3600 + 30 * 60 + 21) * 1000 + 250);
  EXPECT_EQ(rtcm3MsmEpochTime(GnssSystem::Glonass, glo, approx), t);
  // Unknown day (7): the day nearest the approximate time.
  EXPECT_EQ(rtcm3MsmEpochTime(GnssSystem::Glonass, (7u << 27) | (glo & 0x7FFFFFFu), t + 3600.0), t);
  // Moscow Sunday 02:00:00 is Saturday 23:00:18 GPST of the week before.
  const GpsTime sunday = GpsTime::fromCalendar(2025, 8, 30, 23, 0, 18.0);
  EXPECT_EQ(rtcm3MsmEpochTime(GnssSystem::Glonass, 2u * 3600 * 1000, sunday + 7200.0), sunday);
  // The week wraps: tow 1 s seen just before the week's end is in the next week.
  const GpsTime late = GpsTime::fromWeekSow(2381, 604799.0);
  EXPECT_EQ(rtcm3MsmEpochTime(GnssSystem::Gps, 1000, late), GpsTime::fromWeekSow(2382, 1.0));
}

TEST(Rtcm3Msm, SignalIds) {
  EXPECT_EQ(rtcm3MsmSignalCode(GnssSystem::Gps, 2), "1C");
  EXPECT_EQ(rtcm3MsmSignalCode(GnssSystem::Gps, 16), "2L");
  EXPECT_EQ(rtcm3MsmSignalCode(GnssSystem::Galileo, 2), "1C");
  EXPECT_EQ(rtcm3MsmSignalCode(GnssSystem::Galileo, 15), "7Q");
  EXPECT_EQ(rtcm3MsmSignalCode(GnssSystem::Beidou, 2), "2I");
  EXPECT_EQ(rtcm3MsmSignalCode(GnssSystem::Qzss, 16), "2L");
  EXPECT_EQ(rtcm3MsmSignalCode(GnssSystem::Glonass, 8), "2C");
  EXPECT_EQ(rtcm3MsmSignalCode(GnssSystem::Gps, 1), "");
  for (GnssSystem s : {GnssSystem::Gps, GnssSystem::Glonass, GnssSystem::Galileo, GnssSystem::Qzss, GnssSystem::Beidou})
    for (int id = 1; id <= 32; ++id) {
      const std::string code = rtcm3MsmSignalCode(s, id);
      if (!code.empty()) {
        EXPECT_EQ(rtcm3MsmSignalId(s, code), id);
      }
    }
  GnssSystem system;
  int type = 0;
  EXPECT_TRUE(rtcm3MsmType(1127, system, type));
  EXPECT_EQ(system, GnssSystem::Beidou);
  EXPECT_EQ(type, 7);
  EXPECT_FALSE(rtcm3MsmType(1073, system, type));
  EXPECT_FALSE(rtcm3MsmType(1104, system, type));  // SBAS MSM: not decoded
}

// A 1006 laid out field by field from table 3.5-6 (DF002 ... DF028).
TEST(Rtcm3Base, Message1006) {
  detail::BitWriter w;
  w.u(1006, 12);                  // DF002
  w.u(2003, 12);                  // DF003
  w.u(0, 6);                      // DF021
  w.u(1, 1), w.u(1, 1), w.u(1, 1), w.u(0, 1);  // DF022-DF024, DF141
  w.s(-12880374051LL, 38);        // DF025 X, 0.0001 m
  w.u(0, 1), w.u(0, 1);           // DF142, DF001
  w.s(-47364213812LL, 38);        // DF026 Y
  w.u(0, 2);                      // DF364
  w.s(40871497745LL, 38);         // DF027 Z
  w.u(15432, 16);                 // DF028 antenna height
  std::vector<std::uint8_t> stream = makeRtcm3Frame(w.bytes());
  auto truncated = w.bytes();
  truncated.resize(truncated.size() - 5);
  const auto t = makeRtcm3Frame(truncated);
  stream.insert(stream.end(), t.begin(), t.end());
  WarningLog warnings;
  warnings.setSink(nullptr);
  const Rtcm3Log log = decodeRtcm3Bytes(stream, "base.rtcm3", GpsTime::fromCalendar(2025, 1, 1, 0, 0, 0), &warnings);
  ASSERT_TRUE(log.basePosition.has_value());
  EXPECT_EQ(log.basePosition->station, 2003);
  EXPECT_NEAR(log.basePosition->ecef.x(), -1288037.4051, 1e-9);
  EXPECT_NEAR(log.basePosition->ecef.y(), -4736421.3812, 1e-9);
  EXPECT_NEAR(log.basePosition->ecef.z(), 4087149.7745, 1e-9);
  EXPECT_NEAR(log.basePosition->antennaHeight, 1.5432, 1e-12);
  EXPECT_TRUE(log.basePosition->fromMessage1006);
  EXPECT_EQ(log.counts.basePositions, 1u);
  EXPECT_EQ(log.counts.malformed, 1u);  // the truncated second copy
  EXPECT_EQ(warnings.total(), 1u);
}

}  // namespace
}  // namespace slipguard::gnss
