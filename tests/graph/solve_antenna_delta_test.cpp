// ANTENNA: DELTA H/E/N at both ends, on nagoya_static (real data; both headers have 0 0 0): the
// rover's header given a pole (1.5 m up, 0.1 m east, -0.2 m north) moves solution.pos to the
// marker, every epoch by minus the offset, as RTKLIB's rnx2rtkp with the header's delta
// (`ant1-anttype = *`) moves its own on the same two files; the base's delta raises the base's
// ARP and with it the rover; the config's rover_antenna_delta_hen replaces the header's.
#include "slipguard/core/error.h"
#include "slipguard/core/frames.h"
#include "solve_test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace slipguard {
namespace {

const Eigen::Vector3d kPoleHen(1.5, 0.1, -0.2);  // up, east, north (m)

// `obs` with its ANTENNA: DELTA H/E/N line set to `hen`.
std::string withDelta(const std::string& obs, const Eigen::Vector3d& hen, const std::string& path) {
  std::string text = test::readFile(obs);
  const std::string label = "ANTENNA: DELTA H/E/N";
  const auto at = text.find(label);
  const auto lineStart = text.rfind('\n', at) + 1;
  char line[96];
  std::snprintf(line, sizeof line, "%14.4f%14.4f%14.4f", hen[0], hen[1], hen[2]);
  std::string content = line;
  content.resize(60, ' ');
  text.replace(lineStart, at - lineStart, content);
  test::writeFile(path, text);
  return path;
}

std::string nagoya(const std::string& rover, const std::string& base, const std::string& extra) {
  const std::string d = test::sharedData("nagoya_static");
  return "rover: " + rover + "\nbase: " + base + "\nnav: [" + d +
         "/base.nav]\nbase_position_llh: [35.134707705, 136.977577939, 104.853]\nsystems: [G, E, C, J]\n"
         "frequencies: 2\n" + extra;
}

// ENU offsets (at the first record) of b's records from a's, epoch by epoch; both must have the
// same epochs and qualities. `fixedOnly`: only epochs fixed in both, the qualities not compared.
std::vector<Eigen::Vector3d> offsets(const std::vector<io::PosRecord>& a, const std::vector<io::PosRecord>& b,
                                     bool fixedOnly = false) {
  std::vector<Eigen::Vector3d> d;
  EXPECT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    EXPECT_EQ(a[i].time.toString(), b[i].time.toString());
    if (fixedOnly && (a[i].quality != 1 || b[i].quality != 1)) continue;
    if (!fixedOnly) EXPECT_EQ(a[i].quality, b[i].quality) << i;
    d.push_back(ecefToEnu(b[i].ecef, a.front().ecef) - ecefToEnu(a[i].ecef, a.front().ecef));
  }
  return d;
}

Eigen::Vector3d median(std::vector<Eigen::Vector3d> d) {
  Eigen::Vector3d m;
  for (int k = 0; k < 3; ++k) {
    std::vector<double> v;
    for (const auto& x : d) v.push_back(x[k]);
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    m[k] = v[v.size() / 2];
  }
  return m;
}

double worst(const std::vector<Eigen::Vector3d>& d, const Eigen::Vector3d& expected) {
  double w = 0;
  for (const auto& v : d) w = std::max(w, (v - expected).norm());
  return w;
}

std::vector<io::PosRecord> rtklibWithHeaderDelta(const std::string& dir, const std::string& rover, const std::string& base) {
  const std::string d = test::sharedData("nagoya_static");
  test::writeFile(dir + "/rtk.conf",
                  "pos1-posmode =kinematic\npos1-frequency =2\npos1-soltype =combined\npos1-navsys =45\n"
                  "pos2-armode =continuous\nout-solformat =xyz\nant1-anttype =*\nant2-postype =rinexhead\n");
  std::string log;
  EXPECT_EQ(test::runCommand("rnx2rtkp -k " + dir + "/rtk.conf -o " + dir + "/rtk.pos " + rover + " " + base + " " + d +
                                 "/base.nav 2>/dev/null",
                             &log),
            0)
      << log;
  return io::readPosFile(dir + "/rtk.pos");
}

TEST(SolveAntennaDelta, RoverPoleMovesTheSolutionToTheMarkerAsRtklibDoes) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  const std::string work = test::testSubfolder("files");
  const std::string pole = withDelta(dir + "/rover.obs", kPoleHen, work + "/rover_pole.obs");
  const std::string base = dir + "/base.obs";
  const Eigen::Vector3d expected(-kPoleHen[1], -kPoleHen[2], -kPoleHen[0]);  // ENU: the marker under the ARP

  for (const std::string mode : {"batch", "window"}) {
    const std::string m = "mode: " + mode + "\n";
    const io::SolveConfig plain = test::solveYaml(nagoya(dir + "/rover.obs", base, m), "plain_" + mode);
    const io::SolveConfig onPole = test::solveYaml(nagoya(pole, base, m), "pole_" + mode);
    const auto a = test::solutionOf(plain), b = test::solutionOf(onPole);
    ASSERT_EQ(a.size(), 301u) << mode;
    const double w = worst(offsets(a, b), expected);
    std::cout << mode << ": the pole's solution minus the plain one, worst epoch " << w * 1e3 << " mm from -delta\n";
    // The same observations, the same estimated ARP: only the output point moves (measured 0.105
    // mm, the .pos's resolution: 1e-9 deg of latitude is 0.11 mm).
    EXPECT_LT(w, 2e-4) << mode;
    const std::string summary = test::summaryOf(onPole);
    EXPECT_NE(summary.find("\"point\": \"marker\""), std::string::npos) << summary;
    EXPECT_NEAR(test::summaryNumber(summary.substr(summary.find("rover_delta_hen_m")), "h"), 1.5, 1e-12);
    EXPECT_NE(test::readFile(onPole.outputDir + "/solution.pos").find("DELTA H/E/N 1.5000 0.1000 -0.2000"),
              std::string::npos);
    EXPECT_NE(test::summaryOf(plain).find("\"point\": \"arp\""), std::string::npos);
  }

  // RTKLIB on the same two rover files: its marker moves by the same offset. Its two runs do not
  // fix the same epochs (a few epochs fixed in one, float in the other: its filter starts from a
  // different point), so the median over the epochs fixed in both (measured 0.02 mm from -delta).
  const auto ra = rtklibWithHeaderDelta(test::testSubfolder("rtk_plain"), dir + "/rover.obs", base);
  const auto rb = rtklibWithHeaderDelta(test::testSubfolder("rtk_pole"), pole, base);
  ASSERT_GT(ra.size(), 290u);
  const auto rtklibShift = offsets(ra, rb, true);
  ASSERT_GT(rtklibShift.size(), 250u);
  const Eigen::Vector3d m = median(rtklibShift);
  std::cout << "RTKLIB: the pole's solution minus the plain one, median over " << rtklibShift.size()
            << " epochs fixed in both: " << m.transpose() << " m (ENU)\n";
  EXPECT_LT((m - expected).norm(), 5e-4);

  // The config's offset replaces the header's: [0, 0, 0] writes the ARP again.
  const io::SolveConfig arp = test::solveYaml(nagoya(pole, base, "rover_antenna_delta_hen: [0, 0, 0]\n"), "arp");
  const io::SolveConfig plain = test::solveYaml(nagoya(dir + "/rover.obs", base, ""), "plain_again");
  EXPECT_LT(worst(offsets(test::solutionOf(plain), test::solutionOf(arp)), Eigen::Vector3d::Zero()), 1e-9);
}

TEST(SolveAntennaDelta, BaseDeltaRaisesTheBaseArpAndTheRover) {
  SLIPGUARD_REQUIRE_SHARED(dir, "nagoya_static");
  const std::string work = test::testSubfolder("files");
  const std::string raised = withDelta(dir + "/base.obs", Eigen::Vector3d(1.0, 0, 0), work + "/base_raised.obs");
  const io::SolveConfig plain = test::solveYaml(nagoya(dir + "/rover.obs", dir + "/base.obs", ""), "plain");
  const io::SolveConfig up = test::solveYaml(nagoya(dir + "/rover.obs", raised, ""), "raised");
  const io::SolveConfig viaConfig =
      test::solveYaml(nagoya(dir + "/rover.obs", dir + "/base.obs", "base_antenna_delta_hen: [1.0, 0, 0]\n"), "config");
  // The base's ARP 1 m higher over 1 m of baseline: the rover comes out 1 m higher too, to the
  // DD's sensitivity to the base point (measured below 1 mm).
  const auto a = test::solutionOf(plain);
  for (const auto* c : {&up, &viaConfig}) {
    const double w = worst(offsets(a, test::solutionOf(*c)), Eigen::Vector3d(0, 0, 1.0));
    std::cout << c->outputDir << ": rover minus plain, worst epoch " << w * 1e3 << " mm from 1 m up\n";
    EXPECT_LT(w, 1e-3);
  }
}

TEST(SolveAntennaDelta, BadOffsetsAreErrors) {
  const std::string dir = test::testSubfolder("configs");
  for (const char* f : {"r.obs", "b.obs", "n.nav"}) test::writeFile(dir + "/" + f, "");
  const std::string head = "rover: r.obs\nbase: b.obs\nnav: [n.nav]\nbase_position: header\n";
  for (const std::string bad : {"rover_antenna_delta_hen: [1, 2]\n", "rover_antenna_delta_hen: [1000, 0, 0]\n",
                                "base_antenna_delta_hen: [.nan, 0, 0]\n", "rover_antenna_delta_hen: pole\n"}) {
    test::writeFile(dir + "/solve.yaml", head + bad);
    try {
      io::readSolveConfig(dir + "/solve.yaml");
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("antenna_delta_hen"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace slipguard
