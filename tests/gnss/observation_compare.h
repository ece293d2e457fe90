#pragma once
// Reads whole observation files and lists every difference between two of them, observation by
// observation (value, LLI, SSI), for the writer's round trip and the slip injection tests.
#include "slipguard/gnss/rinex_obs_reader.h"

#include <cmath>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace slipguard::test {

inline std::vector<gnss::ObservationEpoch> readAllEpochs(const std::string& path) {
  gnss::RinexObsReader reader(path);
  std::vector<gnss::ObservationEpoch> epochs;
  for (gnss::ObservationEpoch e; reader.next(e);) epochs.push_back(e);
  return epochs;
}

/// Cycles expected to be added to `code` of `sat` at epoch `index` (0 where nothing changes).
using ExpectedShift = std::function<double(std::size_t index, const gnss::SatId& sat, const std::string& code)>;

/// The first `limit` differences between `before` and `after` once `shift` is added to `before`
/// ("" when there are none). Values are compared to the RINEX resolution (0.001), exactly in
/// practice: both sides come from the same F14.3 text.
inline std::string observationDifferences(const std::vector<gnss::ObservationEpoch>& before,
                                          const std::vector<gnss::ObservationEpoch>& after,
                                          const ExpectedShift& shift = {}, int limit = 10) {
  std::ostringstream out;
  int count = 0;
  auto report = [&](std::size_t e, const std::string& what) {
    if (count++ < limit) out << "epoch " << e << ": " << what << "\n";
  };
  if (before.size() != after.size()) out << before.size() << " epochs before, " << after.size() << " after\n";
  for (std::size_t e = 0; e < std::min(before.size(), after.size()); ++e) {
    const auto& a = before[e];
    const auto& b = after[e];
    if (std::abs(a.time - b.time) > 1e-7) report(e, "time " + a.time.toString(7) + " vs " + b.time.toString(7));
    if (a.flag != b.flag) report(e, "flag " + std::to_string(a.flag) + " vs " + std::to_string(b.flag));
    if (std::abs(a.receiverClockOffset - b.receiverClockOffset) > 1e-12) report(e, "receiver clock offset");
    if (a.satellites.size() != b.satellites.size()) {
      report(e, std::to_string(a.satellites.size()) + " vs " + std::to_string(b.satellites.size()) + " satellites");
      continue;
    }
    for (std::size_t s = 0; s < a.satellites.size(); ++s) {
      const auto& sa = a.satellites[s];
      const auto& sb = b.satellites[s];
      const std::string sat = sa.sat.toString();
      if (sa.sat != sb.sat) {
        report(e, "satellite " + sat + " vs " + sb.sat.toString());
        continue;
      }
      if (sa.values.size() != sb.values.size()) report(e, sat + ": a different number of observations");
      for (const auto& [code, va] : sa.values) {
        const auto it = sb.values.find(code);
        if (it == sb.values.end()) {
          report(e, sat + " " + code + " missing after");
          continue;
        }
        const auto& vb = it->second;
        const double expected = va.value + (shift ? shift(e, sa.sat, code) : 0.0);
        if (va.valid() != vb.valid() || (va.valid() && std::abs(expected - vb.value) > 5e-4))
          report(e, sat + " " + code + " " + std::to_string(vb.value) + ", expected " + std::to_string(expected));
        if (va.lli != vb.lli) report(e, sat + " " + code + " LLI " + std::to_string(va.lli) + " vs " + std::to_string(vb.lli));
        if (va.ssi != vb.ssi) report(e, sat + " " + code + " SSI " + std::to_string(va.ssi) + " vs " + std::to_string(vb.ssi));
      }
    }
  }
  if (count > limit) out << "(" << count - limit << " more)\n";
  return out.str();
}

}  // namespace slipguard::test
