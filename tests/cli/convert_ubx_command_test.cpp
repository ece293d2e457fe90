// `slipguard convert ubx-rinex`: the RINEX 3.04 obs + nav it writes read back into what the
// decoder gave (values at the 0.001 resolution, LLI), RTKLIB's rnx2rtkp solves from them, and
// bad input fails cleanly (exit 1, the file named, nothing written).
#include "gnss/observation_compare.h"
#include "test_support.h"

#include "slipguard/gnss/rinex_nav.h"
#include "slipguard/gnss/ubx_reader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace slipguard;

TEST(ConvertUbxCommand, WritesRinexThatReadsBackAndRtklibSolves) {
  SLIPGUARD_REQUIRE_SHARED(ubx, "longmont_walk/gnss_1730.ubx");
  const std::string dir = test::scratchDir();
  std::string output;
  ASSERT_EQ(test::runCommand(test::slipguardBinary() + " convert ubx-rinex " + ubx + " -o " + dir, &output), 0)
      << output;
  EXPECT_NE(output.find("(536 epochs)"), std::string::npos) << output;
  const std::string obsPath = dir + "/gnss_1730.obs", navPath = dir + "/gnss_1730.nav";

  const gnss::UbxLog decoded = gnss::readUbxFile(ubx);
  const auto epochs = test::readAllEpochs(obsPath);
  ASSERT_EQ(epochs.size(), decoded.epochs.size());
  std::size_t values = 0;
  for (std::size_t e = 0; e < epochs.size(); ++e) {
    ASSERT_EQ(epochs[e].satellites.size(), decoded.epochs[e].satellites.size()) << "epoch " << e;
    EXPECT_LT(std::abs(epochs[e].time - decoded.epochs[e].time), 1e-7);
    for (std::size_t s = 0; s < epochs[e].satellites.size(); ++s) {
      const auto& a = epochs[e].satellites[s];
      const auto& b = decoded.epochs[e].satellites[s];
      ASSERT_EQ(a.sat, b.sat);
      ASSERT_EQ(a.values.size(), b.values.size()) << "epoch " << e << " " << a.sat.toString();
      for (const auto& [code, v] : b.values) {
        const auto* read = a.find(code);
        ASSERT_NE(read, nullptr) << code;
        EXPECT_LE(std::abs(read->value - v.value), 0.0005 + 1e-9 * std::abs(v.value)) << code;
        EXPECT_EQ(read->lli, v.lli) << "epoch " << e << " " << a.sat.toString() << " " << code;
        ++values;
      }
    }
  }
  WarningLog warnings;
  const gnss::NavigationData nav = gnss::readRinexNav(navPath, &warnings);
  EXPECT_EQ(warnings.total(), 0u);
  EXPECT_EQ(nav.kepler.size(), decoded.nav.kepler.size());
  std::cout << "[ measured ] read back " << epochs.size() << " epochs, " << values << " values, "
            << nav.kepler.size() << " ephemerides\n";

  if (!test::haveRnx2rtkp()) GTEST_SKIP() << "rnx2rtkp (Debian package rtklib) not installed";
  const std::string pos = dir + "/rtklib.pos";
  ASSERT_EQ(test::runCommand("rnx2rtkp -p 0 -sys G,E -o " + pos + " " + obsPath + " " + navPath, &output), 0)
      << output;
  std::ifstream in(pos);
  std::size_t solutions = 0;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '%') ++solutions;
  std::cout << "[ measured ] rnx2rtkp single-point solutions from the converted files: " << solutions << "\n";
  EXPECT_GE(solutions, 530u);
}

TEST(ConvertUbxCommand, BadInputFailsWithTheFileNamedAndNothingWritten) {
  const std::string dir = test::scratchDir();
  const std::string noise = dir + "/noise.ubx";
  std::string bytes(5000, '\0');
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>((i * 2654435761u) >> 13);
  test::writeFile(noise, bytes);
  std::string output;
  EXPECT_EQ(test::runCommand(test::slipguardBinary() + " convert ubx-rinex " + noise + " -o " + dir + "/out", &output),
            1);
  EXPECT_NE(output.find("noise.ubx"), std::string::npos) << output;
  EXPECT_NE(output.find("no UBX frame"), std::string::npos) << output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/noise.obs"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/noise.nav"));
}
