// The UBX decoder on bad streams: random bytes, a truncated message, a checksum corrupted every
// 100 messages, an inconsistent RXM-RAWX. Each gives a clear error naming the input or counted
// warnings with the byte offset, the rest decoded; never a crash. And the stream can arrive in
// any chunks (transport apart from format).
#include "test_support.h"

#include "slipguard/core/error.h"
#include "slipguard/gnss/ubx_reader.h"

#include <cmath>
#include <cstring>
#include <random>
#include <sstream>

namespace slipguard::gnss {
namespace {

std::vector<std::uint8_t> readBytes(const std::string& path) {
  const std::string text = test::readFile(path);
  return std::vector<std::uint8_t>(text.begin(), text.end());
}

// Byte offset and total length of every good frame of `bytes`, in order.
struct FrameSpan {
  std::uint64_t offset;
  std::size_t size;
  std::uint8_t messageClass, messageId;
};
std::vector<FrameSpan> frameSpans(const std::vector<std::uint8_t>& bytes) {
  std::vector<FrameSpan> spans;
  UbxFrameSplitter splitter([&](const UbxFrame& f) {
    spans.push_back({f.offset, f.payload.size() + 8, f.messageClass, f.messageId});
  });
  splitter.feed(bytes.data(), bytes.size());
  return spans;
}

WarningLog quiet() {
  WarningLog w;
  w.setSink(nullptr);
  return w;
}

TEST(UbxBadInput, EmptyInputIsAClearError) {
  try {
    decodeUbxBytes({}, "empty.ubx");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), "empty.ubx");
    EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos) << e.what();
  }
  EXPECT_THROW(readUbxFile("/nonexistent/rover.ubx"), Error);
}

TEST(UbxBadInput, RandomBytesAreAClearError) {
  std::mt19937 rng(26);
  std::vector<std::uint8_t> bytes(200000);
  for (auto& b : bytes) b = static_cast<std::uint8_t>(rng());
  // Plenty of sync pairs so the splitter's header and checksum paths run, not only the scan.
  for (std::size_t i = 0; i + 1 < bytes.size(); i += 97) bytes[i] = 0xB5, bytes[i + 1] = 0x62;
  WarningLog warnings = quiet();
  try {
    decodeUbxBytes(bytes, "noise.ubx", &warnings);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), "noise.ubx");
    EXPECT_NE(std::string(e.what()).find("no UBX frame"), std::string::npos) << e.what();
  }
  EXPECT_GT(warnings.count("ubx"), 0u);  // the sync pairs whose checksum failed
}

TEST(UbxBadInput, FramesAmongRandomBytesAreAllRecovered) {
  SLIPGUARD_REQUIRE_SHARED(path, "longmont_walk/gnss_1730.ubx");
  const auto clean = readBytes(path);
  const auto spans = frameSpans(clean);
  ASSERT_GT(spans.size(), 300u);
  std::mt19937 rng(7);
  std::vector<std::uint8_t> noisy;
  std::size_t junk = 0;
  for (std::size_t i = 0; i < 300; ++i) {
    const int n = static_cast<int>(rng() % 40);
    for (int k = 0; k < n; ++k) noisy.push_back(k % 5 == 0 ? 0xB5 : static_cast<std::uint8_t>(rng()));
    junk += static_cast<std::size_t>(n);
    noisy.insert(noisy.end(), clean.begin() + spans[i].offset, clean.begin() + spans[i].offset + spans[i].size);
  }
  WarningLog warnings = quiet();
  const UbxLog log = decodeUbxBytes(noisy, "noisy.ubx", &warnings);
  EXPECT_EQ(log.stream.frames, 300u);
  EXPECT_EQ(log.stream.skippedBytes, junk);
  std::size_t rawx = 0;
  for (std::size_t i = 0; i < 300; ++i) rawx += spans[i].messageId == 0x15;
  EXPECT_EQ(log.epochs.size(), rawx);
}

TEST(UbxBadInput, TruncatedLastMessageIsCountedWithItsOffset) {
  SLIPGUARD_REQUIRE_SHARED(path, "longmont_walk/gnss_1730.ubx");
  const auto clean = readBytes(path);
  const auto spans = frameSpans(clean);
  // Cut in the middle of the 100th RXM-RAWX.
  std::size_t rawxSeen = 0, cutFrame = 0;
  for (std::size_t i = 0; i < spans.size(); ++i)
    if (spans[i].messageId == 0x15 && ++rawxSeen == 100) {
      cutFrame = i;
      break;
    }
  ASSERT_GT(cutFrame, 0u);
  const std::uint64_t cutAt = spans[cutFrame].offset + spans[cutFrame].size / 2;
  const std::vector<std::uint8_t> truncated(clean.begin(), clean.begin() + static_cast<std::ptrdiff_t>(cutAt));
  WarningLog warnings;
  std::ostringstream printed;
  warnings.setSink(&printed);
  const UbxLog log = decodeUbxBytes(truncated, "cut.ubx", &warnings);
  EXPECT_EQ(log.epochs.size(), 99u);
  EXPECT_EQ(warnings.count("ubx"), 1u);
  EXPECT_NE(printed.str().find("cut.ubx: byte " + std::to_string(spans[cutFrame].offset) + ": truncated"),
            std::string::npos)
      << printed.str();
  EXPECT_EQ(log.stream.frames, cutFrame);
  EXPECT_EQ(log.stream.badChecksums, 0u);
}

TEST(UbxBadInput, ChecksumErrorEveryHundredMessagesIsCountedAndSkipped) {
  SLIPGUARD_REQUIRE_SHARED(path, "longmont_walk/gnss_1730.ubx");
  auto bytes = readBytes(path);
  const UbxLog reference = decodeUbxBytes(bytes, path);
  const auto spans = frameSpans(bytes);
  std::size_t corrupted = 0, corruptedRawx = 0;
  for (std::size_t i = 99; i < spans.size(); i += 100) {
    bytes[spans[i].offset + spans[i].size - 1] ^= 0x5A;  // CK_B
    ++corrupted;
    corruptedRawx += spans[i].messageId == 0x15;
  }
  WarningLog warnings;
  std::ostringstream printed;
  warnings.setSink(&printed);
  const UbxLog log = decodeUbxBytes(bytes, path, &warnings);
  EXPECT_NE(printed.str().find("byte " + std::to_string(spans[99].offset) + ": UBX checksum error"), std::string::npos)
      << printed.str();
  EXPECT_EQ(log.stream.badChecksums, corrupted);
  EXPECT_EQ(warnings.count("ubx"), corrupted);
  EXPECT_EQ(log.stream.frames, spans.size() - corrupted);
  EXPECT_EQ(log.epochs.size(), reference.epochs.size() - corruptedRawx);
  // Every epoch left is one of the clean decoding's, with the same satellites.
  std::size_t r = 0;
  for (const auto& e : log.epochs) {
    while (r < reference.epochs.size() && reference.epochs[r].time != e.time) ++r;
    ASSERT_LT(r, reference.epochs.size()) << "an epoch the clean file does not have";
    EXPECT_EQ(e.satellites.size(), reference.epochs[r].satellites.size());
  }
  std::cout << "[ measured ] " << spans.size() << " frames, " << corrupted << " corrupted (" << corruptedRawx
            << " RXM-RAWX): " << log.epochs.size() << " of " << reference.epochs.size() << " epochs kept, "
            << log.nav.kepler.size() << " of " << reference.nav.kepler.size() << " ephemerides\n";
}

TEST(UbxBadInput, InconsistentRawxLengthIsACountedWarning) {
  // A well-formed frame (good checksum) whose RXM-RAWX says 3 measurements but holds 1.
  std::vector<std::uint8_t> payload(16 + 32, 0);
  payload[8] = 0x4D, payload[9] = 0x09;  // week 2381
  payload[11] = 3;
  auto bytes = makeUbxFrame(0x02, 0x15, payload);
  const auto good = makeUbxFrame(0x01, 0x07, std::vector<std::uint8_t>(92, 0));  // a NAV-PVT, ignored
  bytes.insert(bytes.begin(), good.begin(), good.end());
  WarningLog warnings = quiet();
  const UbxLog log = decodeUbxBytes(bytes, "short.ubx", &warnings);
  EXPECT_EQ(log.counts.malformed, 1u);
  EXPECT_EQ(log.counts.other, 1u);
  EXPECT_EQ(warnings.count("ubx"), 1u);
  EXPECT_TRUE(log.epochs.empty());
}

TEST(UbxBadInput, ValuesRinexCannotHoldAreLeftOutAndCounted) {
  // GPS L1C/A measurements with a good checksum: G05 with pseudorange NaN, carrier 1e300,
  // Doppler 5 Hz; G07 with nothing valid (no line for it).
  std::vector<std::uint8_t> payload(16 + 64, 0);
  payload[8] = 0x4D, payload[9] = 0x09;  // week 2381
  payload[11] = 2, payload[13] = 1;
  payload[48 + 21] = 7;  // G07: trkStat, Doppler and C/N0 all zero
  const auto putDouble = [&](std::size_t at, double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, 8);
    for (int i = 0; i < 8; ++i) payload[at + i] = static_cast<std::uint8_t>(bits >> (8 * i));
  };
  putDouble(16, std::nan(""));
  putDouble(24, 1e300);
  const float doppler = 5.0f;
  std::uint32_t dbits;
  std::memcpy(&dbits, &doppler, 4);
  for (int i = 0; i < 4; ++i) payload[32 + i] = static_cast<std::uint8_t>(dbits >> (8 * i));
  payload[16 + 21] = 5;     // G05
  payload[16 + 24] = 100;   // lock time 100 ms
  payload[16 + 26] = 40;    // C/N0
  payload[16 + 30] = 0x07;  // pseudorange and carrier valid, half cycle resolved
  WarningLog warnings = quiet();
  const UbxLog log = decodeUbxBytes(makeUbxFrame(0x02, 0x15, payload), "values.ubx", &warnings);
  ASSERT_EQ(log.epochs.size(), 1u);
  EXPECT_EQ(log.epochs[0].satellites.size(), 1u);
  const SatelliteObservation* g05 = log.epochs[0].find(SatId::parse("G05"));
  ASSERT_NE(g05, nullptr);
  EXPECT_EQ(g05->find("C1C"), nullptr);
  EXPECT_EQ(g05->find("L1C"), nullptr);
  ASSERT_NE(g05->find("D1C"), nullptr);
  EXPECT_EQ(g05->find("D1C")->value, 5.0);
  EXPECT_EQ(g05->find("S1C")->value, 40.0);
  EXPECT_EQ(log.counts.droppedValues, 2u);
  EXPECT_EQ(warnings.count("ubx"), 1u);
}

// Galileo pages carry a CRC-24Q: every real E1-B page of the log passes it, and any single
// flipped bit of the 196 it covers (or of the CRC itself) makes the page rejected.
TEST(UbxBadInput, GalileoPageWithAFlippedBitIsRejected) {
  SLIPGUARD_REQUIRE_SHARED(path, "longmont_walk/gnss_1730.ubx");
  const auto bytes = readBytes(path);
  std::vector<std::array<std::uint32_t, 8>> pages;
  std::vector<SatId> sats;
  UbxFrameSplitter splitter([&](const UbxFrame& f) {
    const auto& p = f.payload;
    if (f.messageClass == 0x02 && f.messageId == 0x13 && p[0] == 2 && p[2] == 1 && p.size() >= 8 + 32) {
      std::array<std::uint32_t, 8> page;
      for (int i = 0; i < 8; ++i)
        page[i] = p[8 + 4 * i] | (p[9 + 4 * i] << 8) | (p[10 + 4 * i] << 16) | (std::uint32_t(p[11 + 4 * i]) << 24);
      pages.push_back(page);
      sats.push_back(SatId{GnssSystem::Galileo, p[1]});
    }
  });
  splitter.feed(bytes.data(), bytes.size());
  ASSERT_GT(pages.size(), 100u);
  GalileoInavDecoder good;
  KeplerEphemeris eph;
  std::size_t rejected = 0, flipsRejected = 0, flips = 0;
  for (std::size_t i = 0; i < pages.size(); ++i)
    rejected += good.addPage(sats[i], pages[i], eph) == GalileoInavDecoder::Result::Invalid;
  EXPECT_EQ(rejected, 0u);
  // Bit positions of the even part (0-113) and the odd part (128-233 incl. its CRC).
  for (std::size_t n = 0; n < 20; ++n) {
    for (int bit : {0, 1, 2, 40, 113, 128, 129, 140, 209, 210, 233}) {
      auto page = pages[n];
      page[bit / 32] ^= 1u << (31 - bit % 32);
      GalileoInavDecoder decoder;
      ++flips;
      flipsRejected += decoder.addPage(sats[n], page, eph) == GalileoInavDecoder::Result::Invalid;
    }
  }
  EXPECT_EQ(flipsRejected, flips);
  std::cout << "[ measured ] " << pages.size() << " E1-B pages, all pass the CRC; " << flipsRejected << " of " << flips
            << " single-bit flips rejected\n";
}

TEST(UbxBadInput, AnyChunkingGivesTheSameDecoding) {
  SLIPGUARD_REQUIRE_SHARED(path, "longmont_walk/gnss_1730.ubx");
  const auto bytes = readBytes(path);
  const UbxLog whole = decodeUbxBytes(bytes, path);
  UbxDecoder decoder(path);
  std::mt19937 rng(3);
  for (std::size_t i = 0; i < bytes.size();) {
    const std::size_t n = std::min<std::size_t>(1 + rng() % 700, bytes.size() - i);
    decoder.feed(bytes.data() + i, n);
    i += n;
  }
  decoder.finish();
  const UbxLog& chunked = decoder.log();
  ASSERT_EQ(chunked.epochs.size(), whole.epochs.size());
  EXPECT_EQ(chunked.stream.frames, whole.stream.frames);
  EXPECT_EQ(chunked.stream.skippedBytes, whole.stream.skippedBytes);
  EXPECT_EQ(chunked.nav.kepler.size(), whole.nav.kepler.size());
  for (std::size_t e = 0; e < whole.epochs.size(); ++e) {
    ASSERT_EQ(chunked.epochs[e].satellites.size(), whole.epochs[e].satellites.size());
    for (std::size_t s = 0; s < whole.epochs[e].satellites.size(); ++s) {
      const auto& a = chunked.epochs[e].satellites[s].values;
      const auto& b = whole.epochs[e].satellites[s].values;
      ASSERT_EQ(a.size(), b.size());
      for (auto ia = a.begin(), ib = b.begin(); ia != a.end(); ++ia, ++ib) {
        EXPECT_EQ(ia->first, ib->first);
        EXPECT_EQ(ia->second.value, ib->second.value);
        EXPECT_EQ(ia->second.lli, ib->second.lli);
      }
    }
  }
}

}  // namespace
}  // namespace slipguard::gnss
