#include "slipguard/imu/interpolation_noise.h"

namespace slipguard::imu {

double interpolationMix(const std::vector<double>& fraction, const std::vector<std::uint8_t>& use) {
  double sum = 0;
  long count = 0;
  for (std::size_t k = 0; k < fraction.size() && k < use.size(); ++k) {
    if (!use[k]) continue;
    sum += fraction[k] * (1.0 - fraction[k]);
    ++count;
  }
  return count ? sum / static_cast<double>(count) : 0.0;
}

}  // namespace slipguard::imu
