#pragma once
// Cycle-slip pre-screen of each carrier against its Doppler: between consecutive epochs the
// single-differenced (rover - base) phase changes by what the Doppler integrates to,
//   dphi = phi(t1) - phi(t0) = -(D(t0) + D(t1)) / 2 * dt    (cycles; trapezoid)
// RINEX phase and Doppler have opposite signs (RINEX 3.04: positive Doppler for an approaching
// satellite, whose range and phase decrease; nagoya_static's G05 gains 105 cycles/s
// at D1C = -105 Hz). One band at a time, so a slip on L2 alone shows on L2.
//
// The receiver clocks do not cancel in a single difference: the residual
//   r = lambda (dphi + (D0 + D1) / 2 dt)   (m)
// keeps the change of the clock offset difference less the integral of its drift difference
// (and the clock jumps of a steered receiver), one value for every satellite of a receiver pair
// at an epoch. It is estimated per system as the median of the other satellites' r (leave-one-
// out: a slipped satellite does not pull its own reference, and the two are independent) and
// subtracted; with fewer than two other satellites there is no test.
//
// Threshold from the noise model, per undifferenced observation s^2(el) = a^2 + b^2 / sin^2(el)
// (double_difference.h): the SD phase change has 4 sL^2 (two receivers, two epochs), the
// trapezoid of two SD Dopplers dt^2 sD^2, the median of m others pi/(2m) of their mean variance
// (a normal sample's median; the mean's 1/m below three). The test flags
// |r - median| > z sqrt(var) / lambda cycles, z from the false-alarm probability. With 0.05 m/s
// Doppler and 1 s that is 3.9 * 5.1 cm = 20 cm at the zenith: about one GPS L1 cycle, so
// one-cycle slips on L1 are found only where the Doppler is better than the model says.
#include "slipguard/core/time.h"
#include "slipguard/gnss/types.h"

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace slipguard::gnss {

/// One single-differenced (rover - base) carrier and its Doppler at one epoch.
struct DopplerPhaseSample {
  SatId sat;
  std::string signal;      // the carrier ("L1C"): a satellite's signals are tested apart
  double phaseCycles = 0;  // cycles
  double dopplerHz = 0;    // Hz, RINEX sign; NaN where either receiver has none
  double wavelength = 0;   // m
  double elevation = 0;    // rad
};

struct DopplerPhaseJump {
  double statistic = 0;  // |phase change - Doppler prediction - common term| (cycles)
  double threshold = 0;  // cycles
  bool slip = false;
};

struct DopplerPhaseScreenOptions {
  double carrierSigmaA = 0.003, carrierSigmaB = 0.003;  // m, of one undifferenced carrier
  double dopplerSigmaA = 0.05, dopplerSigmaB = 0.05;    // m/s, of one undifferenced Doppler
  double falseAlarm = 1e-4;                             // per test
  double maxGap = 10.0;                                 // s: a longer interval is not tested
};

class DopplerPhaseScreen {
 public:
  explicit DopplerPhaseScreen(DopplerPhaseScreenOptions options = {});

  /// Tests every sample of the epoch at `t` against the same satellite and signal at its
  /// previous epoch; one result per sample, nullopt where there is no test (first value, a gap,
  /// no Doppler, fewer than two other satellites of the system). The samples become the previous.
  std::vector<std::optional<DopplerPhaseJump>> testEpoch(const GpsTime& t, const std::vector<DopplerPhaseSample>& samples);

 private:
  struct Last {
    GpsTime time;
    double phase = 0, doppler = 0;
  };
  DopplerPhaseScreenOptions options_;
  double z_;
  std::map<std::pair<SatId, std::string>, Last> last_;
};

}  // namespace slipguard::gnss
