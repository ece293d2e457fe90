#include "slipguard/gnss/doppler_phase_screen.h"

#include "slipguard/core/error.h"
#include "slipguard/core/statistics.h"
#include "slipguard/gnss/double_difference.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace slipguard::gnss {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A sample with a previous epoch to test against: its residual and the residual's variance (m).
struct Residual {
  std::size_t index;
  double metres, variance;
};

}  // namespace

DopplerPhaseScreen::DopplerPhaseScreen(DopplerPhaseScreenOptions options) : options_(options) {
  if (!(options_.falseAlarm > 0 && options_.falseAlarm < 1))
    throw Error("Doppler-phase screen: the false-alarm probability must be in (0, 1)");
  z_ = twoSidedNormalQuantile(options_.falseAlarm);
}

std::vector<std::optional<DopplerPhaseJump>> DopplerPhaseScreen::testEpoch(const GpsTime& t,
                                                                           const std::vector<DopplerPhaseSample>& samples) {
  std::map<char, std::vector<Residual>> bySystem;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto& s = samples[i];
    const auto it = last_.find({s.sat, s.signal});
    if (it == last_.end() || !std::isfinite(s.dopplerHz) || !std::isfinite(it->second.doppler)) continue;
    const double dt = t - it->second.time;
    if (!(dt > 0 && dt <= options_.maxGap)) continue;
    const double predicted = -0.5 * (it->second.doppler + s.dopplerHz) * dt;
    const double el = std::max(s.elevation, 0.05);
    const double carrier = elevationVariance(options_.carrierSigmaA, options_.carrierSigmaB, el);
    const double doppler = elevationVariance(options_.dopplerSigmaA, options_.dopplerSigmaB, el);
    // Two receivers and two epochs of phase; the mean of two SD Dopplers (2 sD^2 each) times dt.
    const double variance = 4.0 * carrier + dt * dt * doppler;
    bySystem[s.sat.systemChar()].push_back(
        {i, s.wavelength * (s.phaseCycles - it->second.phase - predicted), variance});
  }

  std::vector<std::optional<DopplerPhaseJump>> out(samples.size());
  for (const auto& [system, residuals] : bySystem) {
    for (const auto& r : residuals) {
      const SatId& sat = samples[r.index].sat;
      std::vector<double> others;
      std::set<SatId> otherSats;
      double varianceSum = 0;
      for (const auto& o : residuals)
        if (samples[o.index].sat != sat) {
          others.push_back(o.metres);
          otherSats.insert(samples[o.index].sat);
          varianceSum += o.variance;
        }
      if (otherSats.size() < 2) continue;
      const double m = static_cast<double>(others.size());
      const double medianVariance = varianceSum / m * (others.size() <= 2 ? 1.0 / m : kPi / (2.0 * m));
      const double lambda = samples[r.index].wavelength;
      DopplerPhaseJump jump;
      jump.statistic = std::abs(r.metres - median(others)) / lambda;
      jump.threshold = z_ * std::sqrt(r.variance + medianVariance) / lambda;
      jump.slip = jump.statistic > jump.threshold;
      out[r.index] = jump;
    }
  }
  for (const auto& s : samples)
    if (std::isfinite(s.phaseCycles)) last_[{s.sat, s.signal}] = Last{t, s.phaseCycles, s.dopplerHz};
  return out;
}

}  // namespace slipguard::gnss
