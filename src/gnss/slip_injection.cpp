#include "slipguard/gnss/slip_injection.h"

#include "slipguard/core/error.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <tuple>
#include <utility>

namespace slipguard::gnss {
namespace {

// A carrier value a slip can move. Some receivers write 0.000 for "no phase": left alone.
bool hasCarrier(const SatelliteObservation& sat, const std::string& code) {
  const ObservationValue* v = sat.find(code);
  return v != nullptr && v->value != 0.0;
}

std::string epochName(std::size_t index, const ObservationEpoch& epoch) {
  return "epoch @" + std::to_string(index) + " (GPST " + epoch.time.toString(3) + ")";
}

// Satellites and (satellite, carrier) pairs that have a carrier value somewhere in the file.
struct FileCarriers {
  std::set<SatId> satellites;
  std::set<std::pair<SatId, std::string>> carriers;
  std::set<std::string> codes;
};

FileCarriers fileCarriers(const std::vector<ObservationEpoch>& epochs) {
  FileCarriers f;
  for (const auto& epoch : epochs)
    for (const auto& sat : epoch.satellites) {
      f.satellites.insert(sat.sat);
      for (const auto& entry : sat.values)
        if (isCarrierPhaseCode(entry.first) && hasCarrier(sat, entry.first)) {
          f.carriers.insert({sat.sat, entry.first});
          f.codes.insert(entry.first);
        }
    }
  return f;
}

std::string joined(const std::set<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out.empty() ? "none" : out;
}

bool parseWholeLong(const std::string& text, long& value) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  value = std::strtol(text.c_str(), &end, 10);
  return errno == 0 && end == text.c_str() + text.size();
}

SlipRequest parseSlipItem(const std::string& item) {
  auto bad = [&](const std::string& why) -> Error {
    return Error("slip '" + item + "': " + why + " (expected WHEN:SAT:SIGNAL:CYCLES, WHEN = GPST seconds or @EPOCH_INDEX)");
  };
  std::vector<std::string> parts;
  std::stringstream ss(item);
  for (std::string part; std::getline(ss, part, ':');) parts.push_back(part);
  if (parts.size() != 4 || item.back() == ':') throw bad("needs four fields separated by ':'");
  SlipRequest r;
  r.text = item;
  if (!parts[0].empty() && parts[0][0] == '@') {
    long index = 0;
    if (!parseWholeLong(parts[0].substr(1), index) || index < 0) throw bad("bad epoch index '" + parts[0] + "'");
    r.epochIndex = static_cast<std::size_t>(index);
  } else {
    try {
      r.time = GpsTime::parse(parts[0]);
    } catch (const Error&) {
      throw bad("bad GPST seconds '" + parts[0] + "'");
    }
  }
  try {
    r.sat = SatId::parse(parts[1]);
  } catch (const Error&) {
    throw bad("bad satellite '" + parts[1] + "'");
  }
  r.signal = parts[2];
  if (!isCarrierPhaseCode(r.signal)) throw bad("'" + r.signal + "' is not a RINEX 3 carrier-phase code such as L1C");
  if (!parseWholeLong(parts[3], r.cycles) || r.cycles == 0) throw bad("cycles must be a non-zero integer, got '" + parts[3] + "'");
  return r;
}

// The epoch at `t` within 1 ms, or epochs.size().
std::size_t epochAt(const std::vector<ObservationEpoch>& epochs, const GpsTime& t) {
  constexpr double kTolerance = 1e-3;
  const auto it = std::lower_bound(epochs.begin(), epochs.end(), t - kTolerance,
                                   [](const ObservationEpoch& e, const GpsTime& x) { return e.time < x; });
  if (it != epochs.end() && std::abs(it->time - t) <= kTolerance) return static_cast<std::size_t>(it - epochs.begin());
  return epochs.size();
}

// Integer draws defined here, so one seed gives the same slips with any standard library.
std::uint64_t uniformBelow(std::mt19937_64& rng, std::uint64_t n) {
  const std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
  const std::uint64_t limit = max - max % n;  // a multiple of n: no modulo bias below it
  std::uint64_t x = 0;
  do x = rng();
  while (x >= limit);
  return x % n;
}

double uniformUnit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

std::vector<SlipRequest> parseSlipList(const std::string& text) {
  std::vector<SlipRequest> requests;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    if (item.empty()) throw Error("slip list '" + text + "': an empty item (two commas, or a comma at an end)");
    requests.push_back(parseSlipItem(item));
  }
  if (requests.empty() || text.back() == ',')
    throw Error("slip list '" + text + "': " + (requests.empty() ? "no slip given" : "a comma at the end"));
  return requests;
}

std::vector<InjectedSlip> placeSlipRequests(const std::vector<SlipRequest>& requests,
                                            const std::vector<ObservationEpoch>& epochs) {
  if (epochs.empty()) throw Error("the file has no observation epoch");
  const FileCarriers file = fileCarriers(epochs);
  std::vector<InjectedSlip> slips;
  std::set<std::tuple<std::size_t, SatId, std::string>> taken;
  for (const auto& r : requests) {
    const std::string what = "slip '" + r.text + "': ";
    std::size_t index = 0;
    if (r.epochIndex) {
      index = *r.epochIndex;
      if (index >= epochs.size())
        throw Error(what + "the file has " + std::to_string(epochs.size()) + " epochs (@0 to @" +
                    std::to_string(epochs.size() - 1) + ")");
    } else {
      index = epochAt(epochs, r.time);
      if (index == epochs.size())
        throw Error(what + "no epoch at GPST " + r.time.toString(3) + " (the file runs from " +
                    epochs.front().time.toString(3) + " to " + epochs.back().time.toString(3) + ")");
    }
    const std::string sat = r.sat.toString();
    if (!file.satellites.count(r.sat)) throw Error(what + "satellite " + sat + " is not in the file");
    if (!file.carriers.count({r.sat, r.signal})) {
      std::set<std::string> ofSat;
      for (const auto& c : file.carriers)
        if (c.first == r.sat) ofSat.insert(c.second);
      throw Error(what + "signal " + r.signal + " of " + sat + " is not in the file (its carriers: " + joined(ofSat) + ")");
    }
    const ObservationEpoch& epoch = epochs[index];
    const SatelliteObservation* observed = epoch.find(r.sat);
    if (observed == nullptr) throw Error(what + sat + " is not observed at " + epochName(index, epoch));
    if (!hasCarrier(*observed, r.signal))
      throw Error(what + sat + " has no " + r.signal + " carrier value at " + epochName(index, epoch));
    if (!taken.insert({index, r.sat, r.signal}).second)
      throw Error(what + "a second slip of " + sat + " " + r.signal + " at " + epochName(index, epoch));
    slips.push_back({index, epoch.time, r.sat, r.signal, r.cycles});
  }
  return slips;
}

std::vector<InjectedSlip> drawRandomSlips(const RandomSlipOptions& o, const std::vector<ObservationEpoch>& epochs) {
  if (o.maxCycles < 1) throw Error("the largest slip must be at least 1 cycle, got " + std::to_string(o.maxCycles));
  if (!(o.bothBandsProbability >= 0.0 && o.bothBandsProbability <= 1.0))
    throw Error("the both-bands probability must be in [0, 1], got " + std::to_string(o.bothBandsProbability));
  const FileCarriers file = fileCarriers(epochs);
  for (const auto& code : o.signals)
    if (!file.codes.count(code))
      throw Error("signal " + code + " is not a carrier phase of the file (its carriers: " + joined(file.codes) + ")");
  auto eligible = [&](const std::string& code) {
    return isCarrierPhaseCode(code) && (o.signals.empty() || std::count(o.signals.begin(), o.signals.end(), code));
  };

  // Per epoch in range: the satellites that have an eligible carrier there.
  std::vector<std::size_t> openEpochs;
  std::map<std::size_t, std::vector<std::size_t>> openSatellites;
  std::size_t pairs = 0;
  for (std::size_t e = 0; e < epochs.size(); ++e) {
    const ObservationEpoch& epoch = epochs[e];
    if ((o.start && epoch.time < *o.start) || (o.end && *o.end < epoch.time)) continue;
    std::vector<std::size_t> sats;
    for (std::size_t s = 0; s < epoch.satellites.size(); ++s)
      for (const auto& entry : epoch.satellites[s].values)
        if (eligible(entry.first) && hasCarrier(epoch.satellites[s], entry.first)) {
          sats.push_back(s);
          break;
        }
    if (sats.empty()) continue;
    pairs += sats.size();
    openEpochs.push_back(e);
    openSatellites[e] = std::move(sats);
  }
  if (pairs < o.count)
    throw Error("asked for " + std::to_string(o.count) + " random slips but only " + std::to_string(pairs) +
                " (epoch, satellite) pairs have an eligible carrier phase" +
                (o.start || o.end ? " in the time range" : ""));

  std::mt19937_64 rng(o.seed);
  std::vector<InjectedSlip> slips;
  for (std::size_t n = 0; n < o.count; ++n) {
    const std::size_t epochSlot = uniformBelow(rng, openEpochs.size());
    const std::size_t e = openEpochs[epochSlot];
    std::vector<std::size_t>& sats = openSatellites[e];
    const std::size_t satSlot = uniformBelow(rng, sats.size());
    const SatelliteObservation& sat = epochs[e].satellites[sats[satSlot]];
    // Swap-remove: this satellite takes no second event at this epoch.
    sats[satSlot] = sats.back();
    sats.pop_back();
    if (sats.empty()) {
      openEpochs[epochSlot] = openEpochs.back();
      openEpochs.pop_back();
    }
    std::vector<std::string> carriers;
    for (const auto& entry : sat.values)
      if (eligible(entry.first) && hasCarrier(sat, entry.first)) carriers.push_back(entry.first);
    const bool allCarriers = uniformUnit(rng) < o.bothBandsProbability;
    const std::size_t pick = uniformBelow(rng, carriers.size());
    const long magnitude = 1 + static_cast<long>(uniformBelow(rng, static_cast<std::uint64_t>(o.maxCycles)));
    const long cycles = (rng() & 1) ? magnitude : -magnitude;
    for (std::size_t c = 0; c < carriers.size(); ++c)
      if (allCarriers || c == pick) slips.push_back({e, epochs[e].time, sat.sat, carriers[c], cycles});
  }
  std::sort(slips.begin(), slips.end(), [](const InjectedSlip& a, const InjectedSlip& b) {
    return std::tie(a.epochIndex, a.sat, a.signal) < std::tie(b.epochIndex, b.sat, b.signal);
  });
  return slips;
}

void applySlips(const std::vector<InjectedSlip>& slips, std::vector<ObservationEpoch>& epochs) {
  for (const auto& slip : slips)
    for (std::size_t e = slip.epochIndex; e < epochs.size(); ++e)
      for (auto& sat : epochs[e].satellites) {
        if (sat.sat != slip.sat) continue;
        const auto it = sat.values.find(slip.signal);
        if (it != sat.values.end() && hasCarrier(sat, slip.signal)) it->second.value += static_cast<double>(slip.cycles);
      }
}

}  // namespace slipguard::gnss
