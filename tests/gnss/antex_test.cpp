// ANTEX reader: both shared files read whole (counts checked against the file's own records,
// counted independently here), spot values against the file's numbers parsed here with a plain
// stream, the LOS correction against a hand computation, bad input named with its line.
#include "slipguard/core/constants.h"
#include "slipguard/core/error.h"
#include "slipguard/gnss/antex.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

namespace slipguard::gnss {
namespace {

std::vector<std::string> lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

bool hasLabel(const std::string& l, const std::string& lab) {
  return l.size() >= 60 + lab.size() && l.compare(60, lab.size(), lab) == 0;
}

std::size_t countLabel(const std::vector<std::string>& ls, const std::string& lab) {
  std::size_t n = 0;
  for (const auto& l : ls) n += hasLabel(l, lab);
  return n;
}

// The numbers of the first line at or after `from` whose text starts with `prefix` (after blanks).
std::vector<double> numbersAfter(const std::vector<std::string>& ls, std::size_t from, const std::string& prefix) {
  for (std::size_t i = from; i < ls.size(); ++i) {
    std::istringstream s(ls[i]);
    std::string first;
    s >> first;
    if (first != prefix) continue;
    std::vector<double> v;
    if (prefix != "NOAZI") v.push_back(std::stod(first));
    for (double x; s >> x;) v.push_back(x);
    return v;
  }
  return {};
}

std::size_t lineOf(const std::vector<std::string>& ls, const std::string& start) {
  for (std::size_t i = 0; i < ls.size(); ++i)
    if (ls[i].rfind(start, 0) == 0 && hasLabel(ls[i], "TYPE / SERIAL NO")) return i;
  return ls.size();
}

void checkWholeFile(const std::string& path) {
  const AntexFile file = AntexFile::read(path);
  const auto ls = lines(path);
  std::size_t frequencies = 0;
  for (const auto& a : file.antennas()) frequencies += a.frequencies.size();
  std::cout << path << ": " << file.antennas().size() << " antennas (" << file.receiverCount() << " receiver, "
            << file.satelliteCount() << " satellite), " << frequencies << " frequencies\n";
  EXPECT_EQ(file.antennas().size(), countLabel(ls, "START OF ANTENNA"));
  EXPECT_EQ(frequencies, countLabel(ls, "START OF FREQUENCY"));
  EXPECT_GT(file.receiverCount(), 0u);
  EXPECT_GT(file.satelliteCount(), 0u);
}

TEST(Antex, ReadsIgs05Whole) {
  SLIPGUARD_REQUIRE_SHARED(path, "antex/igs05.atx");
  checkWholeFile(path);
}

TEST(Antex, ReadsCssrlibTestWhole) {
  SLIPGUARD_REQUIRE_SHARED(path, "antex/cssrlib_test.atx");
  checkWholeFile(path);
  WarningLog warnings;
  const AntexFile file = AntexFile::read(path);
  const auto* jav = file.findReceiver("JAVRINGANT_DM   SCIS", warnings);
  ASSERT_NE(jav, nullptr);
  EXPECT_EQ(jav->type, "JAVRINGANT_DM");
  EXPECT_EQ(warnings.total(), 0u);
}

TEST(Antex, SpotValuesMatchTheFile) {
  SLIPGUARD_REQUIRE_SHARED(path, "antex/igs05.atx");
  const AntexFile file = AntexFile::read(path);
  const auto ls = lines(path);
  WarningLog warnings;
  for (const std::string name : {"JAVRINGANT_DM   NONE", "TRM59800.00     SCIS", "TRM29659.00     NONE"}) {
    const AntexAntenna* a = file.findReceiver(name, warnings);
    ASSERT_NE(a, nullptr) << name;
    const std::size_t at = lineOf(ls, name);
    ASSERT_LT(at, ls.size());
    // The first frequency's NORTH / EAST / UP, its NOAZI row and its last azimuth row.
    std::size_t pcoLine = at;
    while (!hasLabel(ls[pcoLine], "NORTH / EAST / UP")) ++pcoLine;
    std::istringstream pco(ls[pcoLine]);
    double n = 0, e = 0, u = 0;
    pco >> n >> e >> u;
    const AntexFrequency& f = a->frequencies.front();
    EXPECT_NEAR(f.pcoNeu[0], n * 1e-3, 1e-12) << name;
    EXPECT_NEAR(f.pcoNeu[1], e * 1e-3, 1e-12) << name;
    EXPECT_NEAR(f.pcoNeu[2], u * 1e-3, 1e-12) << name;
    const auto noazi = numbersAfter(ls, pcoLine, "NOAZI");
    ASSERT_EQ(noazi.size(), f.noAzimuth.size()) << name;
    for (std::size_t i = 0; i < noazi.size(); ++i) EXPECT_NEAR(f.noAzimuth[i], noazi[i] * 1e-3, 1e-12);
    if (a->dAzimuthDeg > 0) {
      const auto last = numbersAfter(ls, pcoLine, "360.0");
      ASSERT_EQ(last.size(), f.noAzimuth.size() + 1) << name;
      for (std::size_t i = 1; i < last.size(); ++i) EXPECT_NEAR(f.byAzimuth.back()[i - 1], last[i] * 1e-3, 1e-12);
    }
    std::cout << name << " " << f.code << ": PCO N/E/U " << n << " " << e << " " << u << " mm, DAZI "
              << a->dAzimuthDeg << ", " << a->frequencies.size() << " frequencies\n";
  }
  EXPECT_EQ(warnings.total(), 0u);
}

TEST(Antex, LineOfSightCorrectionByHand) {
  SLIPGUARD_REQUIRE_SHARED(path, "antex/igs05.atx");
  const AntexFile file = AntexFile::read(path);
  const auto ls = lines(path);
  WarningLog warnings;
  const AntexAntenna* a = file.findReceiver("JAVRINGANT_DM NONE", warnings);
  ASSERT_NE(a, nullptr);
  ASSERT_EQ(a->dAzimuthDeg, 5.0);
  // G01: PCO and the rows at azimuth 5 and 10, from the file's text.
  const std::size_t at = lineOf(ls, "JAVRINGANT_DM   NONE");
  std::size_t pcoLine = at;
  while (!hasLabel(ls[pcoLine], "NORTH / EAST / UP")) ++pcoLine;
  std::istringstream pco(ls[pcoLine]);
  double n = 0, e = 0, u = 0;
  pco >> n >> e >> u;
  const auto az5 = numbersAfter(ls, pcoLine, "5.0"), az10 = numbersAfter(ls, pcoLine, "10.0");
  // Line of sight at azimuth 7.5 deg, zenith 32.5 deg (between the 30 and 35 deg columns, index 6 and 7).
  const double az = 7.5 * constants::kDegToRad, z = 32.5 * constants::kDegToRad;
  const Eigen::Vector3d los(std::sin(z) * std::sin(az), std::sin(z) * std::cos(az), std::cos(z));
  const double pcv = 0.25 * (az5[7] + az5[8] + az10[7] + az10[8]);  // bilinear at the cell's centre, mm
  const double hand = (-(n * los.y() + e * los.x() + u * los.z()) + pcv) * 1e-3;
  const AntexFrequency* g1 = antexFrequencyFor(*a, GnssSystem::Gps, '1', warnings);
  ASSERT_NE(g1, nullptr);
  const double computed = receiverRangeCorrection(*a, *g1, 3.0 * los);
  std::cout << "JAVRINGANT_DM NONE G01 at az 7.5, zen 32.5: " << computed * 1e3 << " mm (hand " << hand * 1e3 << ")\n";
  EXPECT_NEAR(computed, hand, 1e-9);
  // Straight up: -UP + PCV(0).
  EXPECT_NEAR(receiverRangeCorrection(*a, *g1, Eigen::Vector3d::UnitZ()), (-u + az5[1]) * 1e-3, 1e-12);
  EXPECT_EQ(warnings.total(), 0u);
}

TEST(Antex, FallbacksAreCountedWarnings) {
  SLIPGUARD_REQUIRE_SHARED(path, "antex/igs05.atx");
  const AntexFile file = AntexFile::read(path);
  WarningLog warnings;
  warnings.setSink(nullptr);
  // The cssrlib rover's header names JVDM, a radome not in igs05: NONE with a warning.
  const AntexAntenna* a = file.findReceiver("JAVRINGANT_DM   JVDM", warnings);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->radome, "NONE");
  EXPECT_EQ(warnings.count(kWarnAntexRadomeFallback), 1u);
  // igs05 has G01 / G02 only: Galileo E5a (1176.45 MHz) falls back to G02 (1227.60), E1 to G01.
  ASSERT_EQ(a->find("G05"), nullptr);
  const auto* e5 = antexFrequencyFor(*a, GnssSystem::Galileo, '5', warnings);
  ASSERT_NE(e5, nullptr);
  EXPECT_EQ(e5->code, "G02");
  EXPECT_EQ(antexFrequencyFor(*a, GnssSystem::Galileo, '1', warnings)->code, "G01");
  EXPECT_EQ(warnings.count(kWarnAntexFrequencyFallback), 2u);
  EXPECT_EQ(antexFrequencyFor(*a, GnssSystem::Gps, '2', warnings)->code, "G02");
  EXPECT_EQ(warnings.count(kWarnAntexFrequencyFallback), 2u);
  // Not in the file at all (the sept_3034 base): nullptr, for the caller to count.
  EXPECT_EQ(file.findReceiver("TRM159900.00 SCIS", warnings), nullptr);
}

// A small file built from the first receiver antenna of igs05, then damaged.
std::string smallFile(const std::vector<std::string>& ls, std::size_t& blockStart, std::size_t& blockEnd) {
  std::string text;
  std::size_t i = 0;
  for (; i < ls.size(); ++i) {
    text += ls[i] + "\n";
    if (hasLabel(ls[i], "END OF HEADER")) break;
  }
  blockStart = lineOf(ls, "JAVRINGANT_DM   NONE") - 1;
  for (blockEnd = blockStart; !hasLabel(ls[blockEnd], "END OF ANTENNA"); ++blockEnd) {
  }
  for (std::size_t k = blockStart; k <= blockEnd; ++k) text += ls[k] + "\n";
  return text;
}

TEST(Antex, BadInputNamesTheLine) {
  SLIPGUARD_REQUIRE_SHARED(path, "antex/igs05.atx");
  const auto ls = lines(path);
  std::size_t start = 0, end = 0;
  const std::string good = smallFile(ls, start, end);
  const long headerLines = static_cast<long>(std::count(good.begin(), good.end(), '\n')) - static_cast<long>(end - start + 1);
  ASSERT_EQ(AntexFile::parse(good, "small.atx").antennas().size(), 1u);

  // Truncated: the block cut in the middle of its second frequency.
  const std::size_t cut = good.find("   G02 ");
  ASSERT_NE(cut, std::string::npos);
  const std::string truncated = good.substr(0, good.find('\n', cut + 200) + 1);
  try {
    AntexFile::parse(truncated, "truncated.atx");
    FAIL() << "no error";
  } catch (const Error& e) {
    std::cout << e.what() << "\n";
    EXPECT_EQ(e.file(), "truncated.atx");
    EXPECT_EQ(e.line(), static_cast<long>(std::count(truncated.begin(), truncated.end(), '\n')));
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos);
  }

  // A bad number in the NOAZI row of G01 (line: header + the block's offset of that row).
  std::string bad = good;
  const std::size_t noazi = bad.find("   NOAZI");
  bad.replace(noazi + 8 + 8 * 3, 8, "   -x.92");
  const long noaziLine = static_cast<long>(std::count(bad.begin(), bad.begin() + static_cast<long>(noazi), '\n')) + 1;
  try {
    AntexFile::parse(bad, "bad.atx");
    FAIL() << "no error";
  } catch (const Error& e) {
    std::cout << e.what() << "\n";
    EXPECT_EQ(e.line(), noaziLine);
    EXPECT_GT(noaziLine, headerLines);
    EXPECT_NE(std::string(e.what()).find("PCV"), std::string::npos);
  }

  // Garbage instead of an antenna block; an empty file.
  EXPECT_THROW(AntexFile::parse(good + "hello\n", "garbage.atx"), Error);
  EXPECT_THROW(AntexFile::parse("", "empty.atx"), Error);
  EXPECT_THROW(AntexFile::read("/nonexistent/file.atx"), Error);
}

}  // namespace
}  // namespace slipguard::gnss
