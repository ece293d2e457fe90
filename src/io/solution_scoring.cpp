#include "slipguard/io/solution_scoring.h"

#include "slipguard/core/error.h"
#include "slipguard/core/frames.h"
#include "slipguard/io/csv.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <tuple>

namespace slipguard::io {

AccuracyScore scoreAccuracy(const std::vector<SolutionPoint>& solution,
                            const std::function<std::optional<Eigen::Vector3d>(const GpsTime&)>& truthAt,
                            double wrongFixThreshold) {
  AccuracyScore s;
  std::vector<double> horizontal;
  double sumH2 = 0.0, sumV2 = 0.0;
  std::size_t wrong = 0;
  double bridgedH2 = 0.0;
  for (const auto& p : solution) {
    const auto truth = truthAt(p.time);
    if (!truth) continue;
    const Geodetic g = ecefToGeodetic(*truth);
    const Eigen::Vector3d enu = rotationEcefToEnu(g.lat, g.lon) * (p.position - *truth);
    const double h = enu.head<2>().norm();
    if (p.quality == 7) {
      ++s.bridged;
      bridgedH2 += h * h;
      s.bridgedHorizontalMax = std::max(s.bridgedHorizontalMax, h);
      continue;
    }
    horizontal.push_back(h);
    sumH2 += h * h;
    sumV2 += enu.z() * enu.z();
    ++s.epochs;
    if (p.quality == 1) {
      ++s.fixed;
      if (enu.norm() > wrongFixThreshold) ++wrong;
    }
  }
  if (s.bridged) s.bridgedHorizontalRms = std::sqrt(bridgedH2 / s.bridged);
  if (s.epochs == 0) return s;
  s.fixRate = static_cast<double>(s.fixed) / s.epochs;
  s.horizontalRms = std::sqrt(sumH2 / s.epochs);
  s.verticalRms = std::sqrt(sumV2 / s.epochs);
  std::sort(horizontal.begin(), horizontal.end());
  // Nearest-rank percentile.
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * horizontal.size()));
  s.horizontalP95 = horizontal[std::max<std::size_t>(rank, 1) - 1];
  s.wrongFixRate = s.fixed ? static_cast<double>(wrong) / s.fixed : 0.0;
  return s;
}

std::vector<SlipDecision> readSlipsCsv(const std::string& path) {
  CsvReader csv(path);
  const std::size_t t = csv.column("gpst"), sat = csv.column("sat"), signal = csv.column("signal"),
                    detector = csv.column("detector"), statistic = csv.column("statistic"),
                    threshold = csv.column("threshold"), jump = csv.column("float_jump_cycles"),
                    repaired = csv.column("repaired_cycles"), status = csv.column("status");
  const std::optional<std::size_t> note = csv.findColumn("note");
  std::vector<SlipDecision> decisions;
  std::vector<std::string> f;
  while (csv.next(f)) {
    SlipDecision d;
    d.time = csv.time(f, t);
    d.sat = f[sat];
    d.signal = f[signal];
    d.detector = f[detector];
    d.status = f[status];
    if (d.status != "repaired" && d.status != "new_arc" && d.status != "rejected")
      throw Error("status must be repaired, new_arc or rejected, got '" + d.status + "'", path, csv.lineNumber());
    d.statistic = csv.number(f, statistic);
    d.threshold = csv.number(f, threshold);
    d.floatJumpCycles = f[jump].empty() ? 0.0 : csv.number(f, jump);
    if (!f[repaired].empty()) d.repairedCycles = std::lround(csv.number(f, repaired));
    if (note) d.note = f[*note];
    if (d.status == "repaired" && !d.repairedCycles)
      throw Error("a repaired slip needs repaired_cycles", path, csv.lineNumber());
    decisions.push_back(d);
  }
  return decisions;
}

std::vector<SlipTruth> slipsOnObservedCarriers(const std::vector<SlipTruth>& truth, const std::string& ambiguitiesCsv) {
  CsvReader csv(ambiguitiesCsv);
  const std::size_t sat = csv.column("sat"), signal = csv.column("signal"), first = csv.column("first_gpst"),
                    last = csv.column("last_gpst");
  std::multimap<std::pair<std::string, std::string>, std::pair<GpsTime, GpsTime>> spans;
  std::vector<std::string> f;
  while (csv.next(f)) spans.insert({{f[sat], f[signal]}, {csv.time(f, first), csv.time(f, last)}});
  std::vector<SlipTruth> out;
  for (const auto& s : truth) {
    const auto [from, to] = spans.equal_range({s.sat, s.signal});
    if (std::any_of(from, to, [&](const auto& a) { return s.time - a.second.first >= -0.5 && a.second.second - s.time >= -0.5; }))
      out.push_back(s);
  }
  return out;
}

int slipSizeClass(long cycles) {
  const long n = std::labs(cycles);
  if (n <= 1) return 0;
  if (n == 2) return 1;
  return n <= 5 ? 2 : 3;
}

int outageClass(double seconds) {
  const double upper[5] = {1, 2, 5, 10, 20};
  // A hair of tolerance: an outage of 2 s measured from epoch times is 2 s, not 2.0000001.
  for (int c = 0; c < 5; ++c)
    if (seconds <= upper[c] + 1e-6) return c;
  return 5;
}

SlipScore scoreSlips(const std::vector<SlipDecision>& decisions, const std::vector<SlipTruth>& truth,
                     double timeTolerance, const OutageLookup& outageOf) {
  auto matches = [&](const SlipDecision& d, const SlipTruth& s) {
    return d.sat == s.sat && d.signal == s.signal && std::abs(d.time - s.time) <= timeTolerance;
  };
  // The common integer of each re-acquired group (system, signal, time) whose repair set one:
  // the repaired-minus-true cycles most of the group's common_shift repairs agree on (any one
  // integer is right in DD, but only one: a repair that differs from the others is wrong in DD).
  std::map<std::tuple<char, std::string, std::int64_t>, std::map<long, int>> votes;
  auto groupOf = [](const SlipTruth& s) { return std::make_tuple(s.sat.at(0), s.signal, std::llround(s.time.toSeconds())); };
  for (const auto& s : truth)
    for (const auto& d : decisions)
      if (s.kind != "injected" && d.note == "common_shift" && d.repairedCycles && matches(d, s))
        ++votes[groupOf(s)][*d.repairedCycles - s.cycles];
  std::map<std::tuple<char, std::string, std::int64_t>, long> commonShift;
  for (const auto& [group, count] : votes)
    commonShift[group] =
        std::max_element(count.begin(), count.end(), [](const auto& a, const auto& b) { return a.second < b.second; })->first;
  SlipScore score;
  for (const auto& s : truth) {
    bool detected = false, exact = false;
    const auto shift = s.kind == "injected" ? commonShift.end() : commonShift.find(groupOf(s));
    const long offset = shift == commonShift.end() ? 0 : shift->second;
    for (const auto& d : decisions) {
      if (d.status == "rejected" || !matches(d, s)) continue;
      detected = true;
      if (d.status == "repaired" && d.repairedCycles && *d.repairedCycles - s.cycles == offset) exact = true;
    }
    if (s.kind != "injected") {
      const std::optional<double> outage = outageOf ? outageOf(s) : std::nullopt;
      if (!outage) continue;
      ReacquisitionScore& r = score.byOutage[outageClass(*outage)];
      ++r.reacquired;
      r.detected += detected;
      r.repairedExact += exact;
      continue;
    }
    ++score.injected;
    score.detected += detected;
    score.repairedExact += exact;
    SlipSizeScore& size = score.bySize[slipSizeClass(s.cycles)];
    ++size.injected;
    size.detected += detected;
    size.repairedExact += exact;
  }
  score.missed = score.injected - score.detected;
  // Every alarm where nothing slipped is a false one, whatever became of it: rejected (the
  // re-solve cleared it, at the cost of a split and a jump test), a new arc (an ambiguity lost
  // for nothing) or repaired by a non-zero integer (a slip put into clean data).
  for (const auto& d : decisions) {
    const bool known = std::any_of(truth.begin(), truth.end(), [&](const SlipTruth& s) { return matches(d, s); });
    if (known) continue;
    ++score.falseAlarms;
    (d.status == "rejected" ? score.falseRejected : d.status == "new_arc" ? score.falseNewArcs : score.falseRepairs)++;
  }
  return score;
}

}  // namespace slipguard::io
