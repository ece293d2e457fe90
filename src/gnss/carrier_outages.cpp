#include "slipguard/gnss/carrier_outages.h"

#include "slipguard/core/error.h"
#include "slipguard/gnss/rinex_obs_reader.h"

#include <algorithm>
#include <cmath>

namespace slipguard::gnss {

CarrierOutages::CarrierOutages(const std::vector<ObservationEpoch>& epochs, double interval) { index(epochs, interval); }

CarrierOutages::CarrierOutages(const std::string& obsPath) {
  RinexObsReader reader(obsPath);
  std::vector<ObservationEpoch> epochs;
  for (ObservationEpoch e; reader.next(e);) epochs.push_back(e);
  if (epochs.size() < 2) throw Error("needs at least two epochs to measure outages", obsPath);
  index(epochs, reader.header().interval);
}

void CarrierOutages::index(const std::vector<ObservationEpoch>& epochs, double interval) {
  for (const auto& epoch : epochs)
    for (const auto& sat : epoch.satellites)
      for (const auto& [code, value] : sat.values)
        if (code.size() == 3 && code[0] == 'L' && value.valid() && value.value != 0.0)
          seen_[{sat.sat.toString(), code}].push_back(epoch.time);
  interval_ = interval;
  if (interval_ <= 0.0 && epochs.size() >= 2) {
    std::vector<double> steps;
    for (std::size_t i = 1; i < epochs.size(); ++i) steps.push_back(epochs[i].time - epochs[i - 1].time);
    std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
    interval_ = steps[steps.size() / 2];
  }
}

std::optional<double> CarrierOutages::before(const std::string& sat, const std::string& signal,
                                             const GpsTime& time) const {
  const auto it = seen_.find({sat, signal});
  if (it == seen_.end()) return std::nullopt;
  const std::vector<GpsTime>& times = it->second;
  const auto at = std::lower_bound(times.begin(), times.end(), time - 1e-3);
  if (at == times.end() || std::abs(*at - time) > 1e-3 || at == times.begin()) return std::nullopt;
  return std::max(0.0, (*at - *(at - 1)) - interval_);
}

}  // namespace slipguard::gnss
