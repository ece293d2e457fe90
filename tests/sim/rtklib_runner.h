#pragma once
// Runs RTKLIB's rnx2rtkp on a simulation folder (kinematic L1+L2 RTK and single point, broadcast
// ionosphere, Saastamoinen, GPS+Galileo+BeiDou, continuous AR) and scores both against
// truth.csv: shared by the RTKLIB oracle tests.
#include "test_support.h"

#include "slipguard/io/pos_file.h"
#include "slipguard/io/truth_file.h"

#include <Eigen/Core>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace slipguard::sim {

using slipguard::test::haveRnx2rtkp;

inline std::string rtklibConfig(const Eigen::Vector3d& base) {
  char buf[2048];
  std::snprintf(buf, sizeof buf,
                "pos1-posmode       =kinematic\n"
                "pos1-frequency     =2\n"  // l1+l2
                "pos1-soltype       =forward\n"
                "pos1-elmask        =15\n"
                "pos1-ionoopt       =brdc\n"
                "pos1-tropopt       =saas\n"
                "pos1-sateph        =brdc\n"
                "pos1-navsys        =41\n"  // GPS 1 + Galileo 8 + BeiDou 32
                "pos2-armode        =continuous\n"
                "pos2-arthres       =3\n"
                "out-solformat      =xyz\n"
                "ant2-postype       =xyz\n"
                "ant2-pos1          =%.4f\nant2-pos2          =%.4f\nant2-pos3          =%.4f\n",
                base.x(), base.y(), base.z());
  return buf;
}

struct Score {
  std::size_t epochs = 0, fixedWithin2cm = 0;
  double rms = 0.0;
};

inline Score score(const std::vector<io::PosRecord>& solution, const std::vector<io::TruthRecord>& truth) {
  Score s;
  double sum2 = 0.0;
  for (const auto& r : solution) {
    Eigen::Vector3d p;
    if (!io::interpolateTruth(truth, r.time, p)) continue;
    const double e = (r.ecef - p).norm();
    ++s.epochs;
    sum2 += e * e;
    if (r.quality == 1 && e < 0.02) ++s.fixedWithin2cm;
  }
  s.rms = s.epochs ? std::sqrt(sum2 / s.epochs) : 0.0;
  return s;
}

/// Writes rtk.conf, runs RTK (rtk.pos) and single point (spp.pos) in `dir`, scores them.
inline bool runRtklib(const std::string& dir, const Eigen::Vector3d& base, Score& rtk, Score& spp) {
  slipguard::test::writeFile(dir + "/rtk.conf", rtklibConfig(base));
  std::string log;
  if (slipguard::test::runCommand("rnx2rtkp -y 0 -k " + dir + "/rtk.conf -o " + dir + "/rtk.pos " + dir + "/rover.obs " +
                                      dir + "/base.obs " + dir + "/brdc.nav",
                                  &log) != 0) {
    ADD_FAILURE() << log;
    return false;
  }
  if (slipguard::test::runCommand("rnx2rtkp -y 0 -k " + dir + "/rtk.conf -p 0 -o " + dir + "/spp.pos " + dir + "/rover.obs " +
                                      dir + "/brdc.nav",
                                  &log) != 0) {
    ADD_FAILURE() << log;
    return false;
  }
  const auto truth = io::readTruthCsv(dir + "/truth.csv");
  rtk = score(io::readPosFile(dir + "/rtk.pos"), truth);
  spp = score(io::readPosFile(dir + "/spp.pos"), truth);
  return true;
}

}  // namespace slipguard::sim
