#pragma once
// Cycle-slip pre-screen on the Melbourne-Wubbena combination of two bands of one satellite
// (Melbourne 1985, Wubbena 1985), single-differenced (rover - base):
//   MW = (f1 L1 - f2 L2) / (f1 - f2) - (f1 P1 + f2 P2) / (f1 + f2)   (m; L = lambda phi in m)
// and in wide-lane cycles MW / lambda_WL, lambda_WL = c / (f1 - f2) (86 cm for GPS L1/L2).
// Geometry, clocks, troposphere and (to first order) the ionosphere cancel, so MW stays at the
// wide-lane ambiguity N1 - N2 plus code noise. Slips of n1 and n2 cycles move it by exactly
// n1 - n2 wide-lane cycles:
//   - MW sees every slip with n1 != n2 (one band only, or unequal), and is blind to n1 = n2;
//   - geometry-free (geometry_free_screen.h) moves by lambda1 n1 - lambda2 n2: it sees n1 = n2
//     (by n (lambda1 - lambda2), ~5 cm per cycle on GPS L1/L2) and is blind only where
//     lambda1 n1 = lambda2 n2, e.g. GPS (n1, n2) = (77, 60), which MW sees (17 cycles).
//   So the pair misses nothing but n1 = n2 = 0; small equal slips rest on the GF screen alone.
//
// Test: a jump of MW against the mean of its arc so far (Welford: mean and count since the last
// reset). The variance of one SD MW value follows the noise model, per undifferenced observation
// s^2(el) = a^2 + b^2 / sin^2(el) (double_difference.h), doubled by the single difference:
//   var(MW) = 2 [ (f1^2 sL^2 + f2^2 sL^2) / (f1 - f2)^2 + (f1^2 sP^2 + f2^2 sP^2) / (f1 + f2)^2 ]
// and the mean of n earlier values adds sum(var_i) / n^2. The test flags
// |MW - mean| > z sqrt(var + var(mean)), z from the false-alarm probability (two-sided normal).
// The code noise dominates (~0.3-0.5 wide-lane cycles with 0.3 m code): at 1e-4 a one-cycle
// wide-lane jump is found only where the code is quieter than that. A flagged value or one after
// a gap longer than maxGap starts a new arc (no test). A false alarm so starts an arc at an
// outlier, which the next value then fails more often: on white noise 1.2 x the nominal rate.
#include "slipguard/core/time.h"
#include "slipguard/gnss/types.h"

#include <map>
#include <optional>

namespace slipguard::gnss {

/// Single-differenced (rover - base) observations of two bands of one satellite at one epoch.
struct DualBandSingleDifference {
  double phase1Cycles = 0, phase2Cycles = 0;  // carriers, cycles
  double code1Metres = 0, code2Metres = 0;    // codes, m
  double wavelength1 = 0, wavelength2 = 0;    // m, wavelength1 != wavelength2
};

/// MW / lambda_WL in wide-lane cycles: phi1 - phi2 - (f1 P1 + f2 P2) / ((f1 + f2) lambda_WL).
double melbourneWubbenaCycles(const DualBandSingleDifference& sd);

struct MelbourneWubbenaJump {
  double statistic = 0;  // |MW - mean of the arc| (wide-lane cycles)
  double threshold = 0;  // wide-lane cycles
  bool slip = false;
};

struct MelbourneWubbenaScreenOptions {
  double codeSigmaA = 0.3, codeSigmaB = 0.3;            // m, of one undifferenced code
  double carrierSigmaA = 0.003, carrierSigmaB = 0.003;  // m, of one undifferenced carrier
  double falseAlarm = 1e-4;                            // per test
  double maxGap = 10.0;                                // s: a longer gap starts a new arc (no test)
};

class MelbourneWubbenaScreen {
 public:
  explicit MelbourneWubbenaScreen(MelbourneWubbenaScreenOptions options = {});

  /// Tests the MW of satellite `sat` at `t` (elevation in rad) against the mean of its arc;
  /// nullopt at the first value of an arc. A slip or a gap starts a new arc with this value.
  std::optional<MelbourneWubbenaJump> test(const SatId& sat, const GpsTime& t, const DualBandSingleDifference& sd,
                                           double elevation);

  /// Variance (wide-lane cycles^2) of one SD MW value at `elevation` for these wavelengths.
  double variance(double wavelength1, double wavelength2, double elevation) const;

 private:
  struct Arc {
    GpsTime last;
    double mean = 0;
    double varianceSum = 0;  // of the values in the mean
    long count = 0;
  };
  MelbourneWubbenaScreenOptions options_;
  double z_;
  std::map<SatId, Arc> arcs_;
};

}  // namespace slipguard::gnss
