#pragma once
// RTKLIB's rnx2rtkp on the same files, in the same test: kinematic, broadcast ionosphere,
// Saastamoinen, continuous AR, ratio 3, mask 15 unless asked (DESIGN.md: it models neither
// atmosphere by default), forward or combined (forward + backward). Returns its solution records.
#include "slipguard/io/pos_file.h"
#include "test_support.h"

#include <Eigen/Core>

#include <cstdio>
#include <string>
#include <vector>

namespace slipguard::test {

/// `navsys`: RTKLIB's bit mask (G 1, R 4, E 8, J 16, C 32); `frequencies` as -f; `ionoopt`
/// RTKLIB's pos1-ionoopt (brdc, or est-stec: a slant ionosphere per satellite estimated).
inline std::vector<io::PosRecord> runRtklib(const std::string& dir, const std::string& soltype, int navsys,
                                            int frequencies, const Eigen::Vector3d& base, const std::string& rover,
                                            const std::string& baseObs, const std::string& nav,
                                            int elevationMaskDeg = 15, const std::string& ionoopt = "brdc") {
  char conf[1024];
  std::snprintf(conf, sizeof conf,
                "pos1-posmode =kinematic\npos1-frequency =%d\npos1-soltype =%s\npos1-elmask =%d\n"
                "pos1-ionoopt =%s\npos1-tropopt =saas\npos1-sateph =brdc\npos1-navsys =%d\n"
                "pos2-armode =continuous\npos2-arthres =3\nout-solformat =xyz\n"
                "ant2-postype =xyz\nant2-pos1 =%.4f\nant2-pos2 =%.4f\nant2-pos3 =%.4f\n",
                frequencies, soltype.c_str(), elevationMaskDeg, ionoopt.c_str(), navsys, base.x(), base.y(), base.z());
  const std::string name = dir + "/rtklib_" + soltype + (ionoopt == "brdc" ? "" : "_" + ionoopt);
  writeFile(name + ".conf", conf);
  std::string log;
  if (runCommand("rnx2rtkp -k " + name + ".conf -o " + name + ".pos " + rover + " " + baseObs + " " + nav, &log) != 0) {
    ADD_FAILURE() << log;
    return {};
  }
  return io::readPosFile(name + ".pos");
}

inline double fixRate(const std::vector<io::PosRecord>& solution) {
  std::size_t fixed = 0;
  for (const auto& r : solution) fixed += r.quality == 1;
  return solution.empty() ? 0.0 : static_cast<double>(fixed) / solution.size();
}

}  // namespace slipguard::test
