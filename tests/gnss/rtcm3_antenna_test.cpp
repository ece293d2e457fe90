// 1007 / 1008 / 1033 (rtcm3_antenna.h) laid out by hand from RTCM 10403.3 tables 3.5-9, 3.5-10
// and 3.5-28, the encoder's 1033 decoded back, and the descriptors of a stream in its header.
#include "slipguard/gnss/rtcm3_antenna.h"
#include "slipguard/gnss/rtcm3_frame.h"
#include "slipguard/gnss/rtcm3_reader.h"

#include "src/gnss/rtcm3_bits.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

namespace slipguard::gnss {
namespace {

void counted(detail::BitWriter& w, const std::string& s) {
  w.u(s.size(), 8);
  for (char c : s) w.u(static_cast<std::uint8_t>(c), 8);
}

std::vector<std::uint8_t> message1008(const std::string& antenna, int setup, const std::string& serial) {
  detail::BitWriter w;
  w.u(1008, 12);  // DF002
  w.u(2003, 12);  // DF003
  counted(w, antenna);  // DF029, DF030
  w.u(static_cast<std::uint64_t>(setup), 8);  // DF031
  counted(w, serial);   // DF032, DF033
  return w.bytes();
}

TEST(Rtcm3Antenna, Message1008LaidOutByHand) {
  Rtcm3AntennaDescriptor d;
  std::string problem;
  ASSERT_TRUE(decodeRtcm3AntennaDescriptor(message1008("TRM59800.00     SCIS", 3, "5012345"), d, problem)) << problem;
  EXPECT_EQ(d.station, 2003);
  EXPECT_EQ(d.antenna, "TRM59800.00     SCIS");
  EXPECT_EQ(d.setupId, 3);
  EXPECT_EQ(d.antennaSerial, "5012345");
  EXPECT_FALSE(d.hasReceiver);
}

TEST(Rtcm3Antenna, Message1033RoundTripAndA1007KeepsTheReceiver) {
  Rtcm3AntennaDescriptor in;
  in.station = 17, in.antenna = "LEIAR25.R4      LEIT", in.setupId = 1, in.antennaSerial = "725123";
  in.receiverType = "SEPT MOSAIC-X5", in.receiverFirmware = "4.14.4", in.receiverSerial = "3604480";
  const auto m = encodeRtcm3AntennaDescriptor(in);
  // 12 + 12 + 5 counts of 8 bits + 8 setup + 20 + 6 + 14 + 6 + 7 characters.
  EXPECT_EQ(m.size(), (12 + 12 + 5 * 8 + 8 + 8 * (20 + 6 + 14 + 6 + 7) + 7) / 8u);
  Rtcm3AntennaDescriptor out;
  std::string problem;
  ASSERT_TRUE(decodeRtcm3AntennaDescriptor(m, out, problem)) << problem;
  EXPECT_EQ(out.station, 17);
  EXPECT_EQ(out.antenna, in.antenna);
  EXPECT_EQ(out.setupId, 1);
  EXPECT_EQ(out.antennaSerial, in.antennaSerial);
  EXPECT_EQ(out.receiverType, in.receiverType);
  EXPECT_EQ(out.receiverFirmware, in.receiverFirmware);
  EXPECT_EQ(out.receiverSerial, in.receiverSerial);
  EXPECT_TRUE(out.hasReceiver);
  // A later 1007 (1008 without the serial) changes the antenna only.
  detail::BitWriter w;
  w.u(1007, 12), w.u(17, 12);
  counted(w, "TRM57971.00     NONE");
  w.u(0, 8);
  ASSERT_TRUE(decodeRtcm3AntennaDescriptor(w.bytes(), out, problem)) << problem;
  EXPECT_EQ(out.antenna, "TRM57971.00     NONE");
  EXPECT_EQ(out.antennaSerial, in.antennaSerial);
  EXPECT_EQ(out.receiverType, in.receiverType);
}

TEST(Rtcm3Antenna, CountsBeyondThePayloadAreRejected) {
  auto m = message1008("TRM59800.00     SCIS", 3, "5012345");
  m.resize(m.size() - 3);
  Rtcm3AntennaDescriptor d;
  d.antenna = "KEPT";
  std::string problem;
  EXPECT_FALSE(decodeRtcm3AntennaDescriptor(m, d, problem));
  EXPECT_NE(problem.find("shorter than its character counts"), std::string::npos) << problem;
  EXPECT_EQ(d.antenna, "KEPT");  // left as it was
  detail::BitWriter w;
  w.u(1005, 12);
  EXPECT_FALSE(decodeRtcm3AntennaDescriptor(w.bytes(), d, problem));
}

// In a stream: the antenna into the header's antenna type (which ANT # / TYPE and the ANTEX
// lookup read), the receiver from 1033; a bad copy counted with its byte offset.
TEST(Rtcm3Antenna, StreamHeaderAndABadCopy) {
  Rtcm3AntennaDescriptor d;
  d.antenna = "JAVRINGANT_DM   SCIS", d.receiverType = "JAVAD TRE_3 DELTA";
  std::vector<std::uint8_t> stream = makeRtcm3Frame(encodeRtcm3AntennaDescriptor(d));
  auto bad = message1008("X", 0, "1");
  bad[3] = 0xFF;  // DF029 = 255 characters, far beyond the payload
  const std::size_t badOffset = stream.size();
  const auto f = makeRtcm3Frame(bad);
  stream.insert(stream.end(), f.begin(), f.end());
  WarningLog warnings;
  std::ostringstream printed;
  warnings.setSink(&printed);
  const Rtcm3Log log = decodeRtcm3Bytes(stream, "ant.rtcm3", GpsTime::fromCalendar(2025, 1, 1, 0, 0, 0), &warnings);
  EXPECT_EQ(log.header.antennaType, "JAVRINGANT_DM   SCIS");
  EXPECT_EQ(log.header.receiverType, "JAVAD TRE_3 DELTA");
  EXPECT_EQ(log.counts.antennaDescriptors, 1u);
  EXPECT_EQ(log.counts.malformed, 1u);
  EXPECT_NE(printed.str().find("byte " + std::to_string(badOffset) + ": 1008"), std::string::npos) << printed.str();
}

}  // namespace
}  // namespace slipguard::gnss
