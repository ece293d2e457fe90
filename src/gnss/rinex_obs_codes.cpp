#include "slipguard/gnss/rinex_obs_codes.h"

#include <algorithm>
#include <map>
#include <set>
#include <tuple>

namespace slipguard::gnss {

bool isKnownRinex3Code(const std::string& code) {
  if (code == "X1") return true;
  if (code.size() != 3) return false;
  const char type = code[0], band = code[1], attribute = code[2];
  if (type != 'C' && type != 'L' && type != 'D' && type != 'S') return false;
  if (band < '1' || band > '9') return false;
  return attribute >= 'A' && attribute <= 'Z';
}

namespace {

bool has(const std::vector<std::string>& codes, const char* code) {
  return std::find(codes.begin(), codes.end(), code) != codes.end();
}

// RINEX 3 name of one RINEX 2 code for one system, "" if unknown.
std::string mapOne(char system, const std::string& c2, const std::vector<std::string>& all) {
  if (c2.size() != 2) return "";
  const char type = c2[0], band = c2[1];
  const bool p1 = type == 'P', code = type == 'C';
  if (type != 'C' && type != 'L' && type != 'D' && type != 'S' && type != 'P') return "";
  const char t = p1 ? 'C' : type;  // P1/P2 are code observables
  auto make = [&](char b, char attribute) { return std::string{t, b, attribute}; };
  switch (system) {
    case 'G':
      if (band == '1') return make('1', p1 ? 'W' : 'C');
      if (band == '2') {
        if (p1) return make('2', 'W');
        if (code) return make('2', 'X');
        return make('2', has(all, "P2") ? 'W' : (has(all, "C2") ? 'X' : 'W'));
      }
      if (band == '5' && !p1) return make('5', 'X');
      return "";
    case 'R':
      if (band == '1') return make('1', p1 ? 'P' : 'C');
      if (band == '2') {
        if (p1) return make('2', 'P');
        if (code) return make('2', 'C');
        return make('2', has(all, "P2") ? 'P' : 'C');
      }
      return "";
    case 'E':
      if (!p1 && (band == '1' || band == '5' || band == '6' || band == '7' || band == '8')) return make(band, 'X');
      return "";
    case 'J':
      if (p1) return "";
      if (band == '1') return make('1', 'C');
      if (band == '2') return make('2', 'X');
      if (band == '5') return make('5', 'X');
      return "";
    case 'S':
      if (p1) return "";
      if (band == '1') return make('1', 'C');
      if (band == '5') return make('5', 'X');
      return "";
    case 'C':
      if (p1) return "";
      if (band == '1' || band == '2') return make('2', 'I');
      if (band == '7') return make('7', 'I');
      if (band == '6') return make('6', 'I');
      return "";
    default:
      return "";
  }
}

}  // namespace

std::vector<std::string> mapRinex2Codes(char system, const std::vector<std::string>& rinex2Codes,
                                        std::vector<std::string>* unknown) {
  std::vector<std::string> mapped;
  std::set<std::string> used;
  for (const auto& c2 : rinex2Codes) {
    std::string c3 = mapOne(system, c2, rinex2Codes);
    if (c3.empty() || !used.insert(c3).second) {
      if (unknown) unknown->push_back(c2);
      c3.clear();
    }
    mapped.push_back(c3);
  }
  return mapped;
}

void setObservedTypes(ObservationHeader& header, const std::vector<ObservationEpoch>& epochs) {
  std::map<char, std::set<std::string>> seen;
  for (const auto& e : epochs)
    for (const auto& s : e.satellites)
      for (const auto& [code, value] : s.values) seen[s.sat.systemChar()].insert(code);
  static const std::string kinds = "CLDS";
  const auto rinexOrder = [](const std::string& a, const std::string& b) {
    return std::make_tuple(a[1], a[2], kinds.find(a[0])) < std::make_tuple(b[1], b[2], kinds.find(b[0]));
  };
  header.version = 3.04;
  header.types.clear();
  for (const auto& [system, codes] : seen) {
    std::vector<std::string> ordered(codes.begin(), codes.end());
    std::sort(ordered.begin(), ordered.end(), rinexOrder);
    header.types[system] = ordered;
  }
  header.fileSystem = header.types.size() == 1 ? header.types.begin()->first : 'M';
  if (!epochs.empty()) header.firstObservation = epochs.front().time;
}

}  // namespace slipguard::gnss
