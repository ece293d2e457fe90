#include "slipguard/io/ambiguity_scoring.h"

#include "slipguard/core/error.h"
#include "slipguard/io/csv.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace slipguard::io {

namespace {

constexpr double kTimeTolerance = 1e-3;  // s: epoch tags of one file agree to the microsecond

long integerField(const CsvReader& csv, const std::vector<std::string>& f, std::size_t col) {
  const double v = csv.number(f, col);
  if (v != std::round(v)) throw Error("expected an integer, got '" + f[col] + "'", csv.path(), csv.lineNumber());
  return std::lround(v);
}

}  // namespace

std::vector<AmbiguityTruth> readAmbiguitiesTruthCsv(const std::string& path) {
  CsvReader csv(path);
  const std::size_t t = csv.column("gpst"), receiver = csv.column("receiver"), sat = csv.column("sat"),
                    signal = csv.column("signal"), integer = csv.column("integer");
  std::vector<AmbiguityTruth> out;
  std::vector<std::string> f;
  while (csv.next(f)) {
    AmbiguityTruth r;
    r.time = csv.time(f, t);
    r.receiver = f[receiver];
    if (r.receiver != "rover" && r.receiver != "base")
      throw Error("receiver must be rover or base, got '" + r.receiver + "'", path, csv.lineNumber());
    r.sat = f[sat];
    r.signal = f[signal];
    r.integer = integerField(csv, f, integer);
    out.push_back(r);
  }
  return out;
}

std::vector<AmbiguityArcRow> readAmbiguitiesCsv(const std::string& path) {
  CsvReader csv(path);
  const std::size_t arc = csv.column("arc"), sat = csv.column("sat"), signal = csv.column("signal"),
                    baseSignal = csv.column("base_signal"), first = csv.column("first_gpst"),
                    last = csv.column("last_gpst"), ref = csv.column("ref_arc"), fixed = csv.column("fixed_dd_cycles");
  const auto floatCol = csv.findColumn("float_dd_cycles"), sigmaCol = csv.findColumn("sigma_cycles");
  std::vector<AmbiguityArcRow> rows;
  std::vector<std::string> f;
  while (csv.next(f)) {
    AmbiguityArcRow r;
    r.arc = static_cast<int>(integerField(csv, f, arc));
    r.refArc = static_cast<int>(integerField(csv, f, ref));
    r.sat = f[sat];
    r.signal = f[signal];
    r.baseSignal = f[baseSignal];
    r.first = csv.time(f, first);
    r.last = csv.time(f, last);
    if (!f[fixed].empty()) r.fixedDd = integerField(csv, f, fixed);
    if (floatCol && sigmaCol && !f[*floatCol].empty() && !f[*sigmaCol].empty()) {
      r.floatDd = csv.number(f, *floatCol);
      r.sigma = csv.number(f, *sigmaCol);
    }
    if (r.arc != static_cast<int>(rows.size()))
      throw Error("arc ids must count up from 0 in row order, got " + f[arc], path, csv.lineNumber());
    rows.push_back(r);
  }
  for (const auto& r : rows)
    if (r.refArc < 0 || r.refArc >= static_cast<int>(rows.size()))
      throw Error("arc " + std::to_string(r.arc) + "'s ref_arc " + std::to_string(r.refArc) + " is not in the file", path);
  return rows;
}

AmbiguityScore scoreFixedDds(const std::vector<AmbiguityArcRow>& rows, const DdTruth& truth) {
  AmbiguityScore s;
  double sumSquares = 0;
  for (const auto& r : rows) {
    if (!r.fixedDd || r.refArc == r.arc) continue;
    ++s.fixedDd;
    const AmbiguityArcRow& ref = rows[static_cast<std::size_t>(r.refArc)];
    const std::optional<long> t = truth(r, ref);
    if (t && r.floatDd && r.sigma && *r.sigma > 0) {
      const double z = (*r.floatDd - static_cast<double>(*t)) / *r.sigma;
      sumSquares += z * z;
      ++s.normalizedFloatErrors;
    }
    if (!t) {
      ++s.unknown;
    } else if (*t == *r.fixedDd) {
      ++s.right;
    } else {
      ++s.wrong;
      s.wrongDds.push_back({r, ref, *r.fixedDd, *t});
    }
  }
  if (s.normalizedFloatErrors > 0) s.normalizedFloatErrorRms = std::sqrt(sumSquares / static_cast<double>(s.normalizedFloatErrors));
  return s;
}

AmbiguityTruthTable::AmbiguityTruthTable(const std::vector<AmbiguityTruth>& records) {
  for (const auto& r : records) rows_[{r.receiver, r.sat, r.signal}].push_back({r.time, r.integer});
  for (auto& [key, list] : rows_)
    std::stable_sort(list.begin(), list.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
}

std::optional<long> AmbiguityTruthTable::at(const std::string& receiver, const std::string& sat, const std::string& signal,
                                            const GpsTime& t) const {
  const auto it = rows_.find({receiver, sat, signal});
  if (it == rows_.end()) return std::nullopt;
  std::optional<long> value;
  for (const auto& [from, integer] : it->second) {
    if (from - t > kTimeTolerance) break;
    value = integer;
  }
  return value;
}

std::optional<long> AmbiguityTruthTable::singleDifference(const std::string& sat, const std::string& signal,
                                                          const std::string& baseSignal, const GpsTime& t) const {
  const auto rover = at("rover", sat, signal, t), base = at("base", sat, baseSignal, t);
  if (!rover || !base) return std::nullopt;
  return *rover - *base;
}

std::vector<CommonShift> commonShifts(const std::vector<SlipDecision>& decisions, const AmbiguityTruthTable& truth,
                                      const std::vector<AmbiguityArcRow>& rows) {
  auto baseSignalOf = [&](const std::string& sat, const std::string& signal) {
    for (const auto& r : rows)
      if (r.sat == sat && r.signal == signal) return r.baseSignal;
    return signal;
  };
  // Per group and epoch: how many of its repairs give each k.
  std::map<std::tuple<char, std::string, std::int64_t>, std::pair<GpsTime, std::map<long, int>>> votes;
  for (const auto& d : decisions) {
    if (d.note != "common_shift" || !d.repairedCycles || d.sat.empty()) continue;
    const std::string base = baseSignalOf(d.sat, d.signal);
    const auto after = truth.singleDifference(d.sat, d.signal, base, d.time);
    const auto before = truth.singleDifference(d.sat, d.signal, base, d.time - 10 * kTimeTolerance);
    if (!after || !before) continue;
    auto& v = votes[{d.sat.at(0), d.signal, std::llround(d.time.toSeconds())}];
    v.first = d.time;
    ++v.second[*d.repairedCycles - (*after - *before)];
  }
  std::vector<CommonShift> shifts;
  for (const auto& [key, v] : votes) {
    const auto best = std::max_element(v.second.begin(), v.second.end(),
                                       [](const auto& a, const auto& b) { return a.second < b.second; });
    if (best->first != 0) shifts.push_back({std::get<0>(key), std::get<1>(key), v.first, best->first});
  }
  return shifts;
}

DdTruth simulatedDdTruth(const AmbiguityTruthTable& truth, std::vector<CommonShift> shifts) {
  return [&truth, shifts = std::move(shifts)](const AmbiguityArcRow& arc, const AmbiguityArcRow& ref) -> std::optional<long> {
    auto trueSd = [&](const AmbiguityArcRow& a) -> std::optional<long> {
      std::optional<long> sd = truth.singleDifference(a.sat, a.signal, a.baseSignal, a.first);
      if (!sd) return std::nullopt;
      for (const auto& s : shifts)
        if (s.system == a.sat.at(0) && s.signal == a.signal && s.time - a.first <= kTimeTolerance) *sd += s.cycles;
      return sd;
    };
    const auto a = trueSd(arc), r = trueSd(ref);
    if (!a || !r) return std::nullopt;
    return *a - *r;
  };
}

}  // namespace slipguard::io
