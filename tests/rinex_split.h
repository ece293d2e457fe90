#pragma once
// Cuts a RINEX 3 observation file into two pieces at an epoch, as a receiver's hourly files are
// (each with the whole header), for the tests of reading a list of files as one session.
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace slipguard::test {

struct RinexPieces {
  std::string first, second;  // the texts of the two pieces
  std::size_t epochs = 0;     // epochs of the whole file
};

/// `text` split so that the first piece holds epochs [0, at) and the second [at - overlap, end):
/// `overlap` epochs are in both (the same epoch at the edge of two files).
inline RinexPieces splitRinex3(const std::string& text, std::size_t at, std::size_t overlap = 0) {
  std::istringstream in(text);
  std::string line, header;
  std::vector<std::string> epochs;
  bool inHeader = true;
  while (std::getline(in, line)) {
    if (inHeader) {
      header += line + "\n";
      if (line.find("END OF HEADER") != std::string::npos) inHeader = false;
      continue;
    }
    if (!line.empty() && line[0] == '>') epochs.emplace_back();
    if (!epochs.empty()) epochs.back() += line + "\n";
  }
  RinexPieces p;
  p.epochs = epochs.size();
  p.first = header;
  p.second = header;
  for (std::size_t i = 0; i < epochs.size(); ++i) {
    if (i < at) p.first += epochs[i];
    if (i + overlap >= at) p.second += epochs[i];
  }
  return p;
}

}  // namespace slipguard::test
