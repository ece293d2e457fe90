#include "slipguard/gnss/melbourne_wubbena_screen.h"

#include "slipguard/core/error.h"
#include "slipguard/core/statistics.h"
#include "slipguard/gnss/double_difference.h"

#include <algorithm>
#include <cmath>

namespace slipguard::gnss {
namespace {

// Frequencies in units of c (1 / wavelength): the formulas only need their ratios.
struct Bands {
  double f1, f2, wideLane;  // 1/m, 1/m, m
  explicit Bands(double wavelength1, double wavelength2)
      : f1(1.0 / wavelength1), f2(1.0 / wavelength2), wideLane(1.0 / (f1 - f2)) {}
};

}  // namespace

double melbourneWubbenaCycles(const DualBandSingleDifference& sd) {
  const Bands b(sd.wavelength1, sd.wavelength2);
  // The wide-lane phase in cycles is phi1 - phi2; the narrow-lane code in wide-lane cycles.
  const double narrowLaneCode = (b.f1 * sd.code1Metres + b.f2 * sd.code2Metres) / (b.f1 + b.f2);
  return sd.phase1Cycles - sd.phase2Cycles - narrowLaneCode / b.wideLane;
}

MelbourneWubbenaScreen::MelbourneWubbenaScreen(MelbourneWubbenaScreenOptions options) : options_(options) {
  if (!(options_.falseAlarm > 0 && options_.falseAlarm < 1))
    throw Error("Melbourne-Wubbena screen: the false-alarm probability must be in (0, 1)");
  z_ = twoSidedNormalQuantile(options_.falseAlarm);
}

double MelbourneWubbenaScreen::variance(double wavelength1, double wavelength2, double elevation) const {
  const Bands b(wavelength1, wavelength2);
  const double el = std::max(elevation, 0.05);
  const double carrier = elevationVariance(options_.carrierSigmaA, options_.carrierSigmaB, el);
  const double code = elevationVariance(options_.codeSigmaA, options_.codeSigmaB, el);
  const double sumSquares = b.f1 * b.f1 + b.f2 * b.f2;
  const double metres = carrier * sumSquares / ((b.f1 - b.f2) * (b.f1 - b.f2)) +
                        code * sumSquares / ((b.f1 + b.f2) * (b.f1 + b.f2));
  // Two receivers (single difference); metres to wide-lane cycles.
  return 2.0 * metres / (b.wideLane * b.wideLane);
}

std::optional<MelbourneWubbenaJump> MelbourneWubbenaScreen::test(const SatId& sat, const GpsTime& t,
                                                                 const DualBandSingleDifference& sd,
                                                                 double elevation) {
  const double mw = melbourneWubbenaCycles(sd);
  const double v = variance(sd.wavelength1, sd.wavelength2, elevation);
  Arc& arc = arcs_[sat];
  const double dt = t - arc.last;
  std::optional<MelbourneWubbenaJump> out;
  if (arc.count > 0 && dt > 0 && dt <= options_.maxGap) {
    const double n = static_cast<double>(arc.count);
    MelbourneWubbenaJump jump;
    jump.statistic = std::abs(mw - arc.mean);
    jump.threshold = z_ * std::sqrt(v + arc.varianceSum / (n * n));
    jump.slip = jump.statistic > jump.threshold;
    out = jump;
  }
  if (!out || out->slip) arc = Arc{};  // a new arc starts with this value
  arc.last = t;
  ++arc.count;
  arc.mean += (mw - arc.mean) / static_cast<double>(arc.count);
  arc.varianceSum += v;
  return out;
}

}  // namespace slipguard::gnss
