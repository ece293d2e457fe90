// RinexObsReader over a list of files of one receiver (hourly or 15-minute pieces of a session):
// ordered by their first epochs, headers checked and joined, and read one after the other.
#include "slipguard/gnss/rinex_obs_reader.h"

#include "slipguard/core/error.h"

#include <algorithm>

namespace slipguard::gnss {

namespace {

struct FileStart {
  std::string path;
  bool hasEpoch = false;
  GpsTime first;
};

// The header and first epoch of a file, read on their own (warnings of this look are dropped:
// the file is read again in full later, where they count).
FileStart lookAtFile(const std::string& path, ObservationHeader& header) {
  WarningLog quiet;
  quiet.setSink(nullptr);
  RinexObsReader reader(path, &quiet);
  header = reader.header();
  FileStart f{path, false, {}};
  ObservationEpoch e;
  if (reader.next(e)) {
    f.hasEpoch = true;
    f.first = e.time;
  }
  return f;
}

}  // namespace

RinexObsReader::RinexObsReader(const std::vector<std::string>& paths, WarningLog* warnings)
    : warnings_(warnings ? warnings : &ownWarnings_) {
  if (paths.empty()) throw Error("no RINEX observation file given");
  if (paths.size() == 1) {  // one file: read as by the path constructor, without a first look
    name_ = paths.front();
    input_ = std::make_unique<RinexInput>(name_);
    in_ = &input_->stream();
    readHeader();
    return;
  }
  std::vector<FileStart> files;
  std::vector<ObservationHeader> headers;
  for (const auto& path : paths) {
    headers.emplace_back();
    files.push_back(lookAtFile(path, headers.back()));
  }
  // Time order of the first epochs; a file without epochs goes last (it adds nothing).
  std::vector<std::size_t> order(files.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (files[a].hasEpoch != files[b].hasEpoch) return files[a].hasEpoch;
    return files[a].hasEpoch && files[a].first < files[b].first;
  });
  name_ = files[order[0]].path;
  input_ = std::make_unique<RinexInput>(name_);
  in_ = &input_->stream();
  readHeader();
  for (std::size_t k = 1; k < order.size(); ++k) {
    joinHeader(headers[order[k]], files[order[k]].path);
    nextFiles_.push_back(files[order[k]].path);
  }
  std::reverse(nextFiles_.begin(), nextFiles_.end());  // taken from the back
}

// What must agree for two files to be one receiver's session; the observation types may differ
// (a value is kept under its code, whatever its column): the union is the header's.
void RinexObsReader::joinHeader(const ObservationHeader& other, const std::string& otherName) {
  auto disagree = [&](const std::string& what, const std::string& a, const std::string& b) {
    throw Error("not the same receiver as " + name_ + ": " + what + " '" + b + "' here, '" + a + "' there", otherName);
  };
  if (other.markerName != header_.markerName) disagree("MARKER NAME", header_.markerName, other.markerName);
  if (other.receiverType != header_.receiverType) disagree("receiver type", header_.receiverType, other.receiverType);
  if (other.antennaType != header_.antennaType) disagree("antenna type", header_.antennaType, other.antennaType);
  if ((other.antennaDeltaHen - header_.antennaDeltaHen).norm() > 1e-4)
    throw Error("not the same antenna set-up as " + name_ + ": ANTENNA: DELTA H/E/N differs", otherName);
  for (const auto& [system, codes] : other.types) {
    auto& mine = header_.types[system];
    for (const auto& code : codes)
      if (std::find(mine.begin(), mine.end(), code) == mine.end()) mine.push_back(code);
  }
  for (const auto& [slot, channel] : other.glonassChannels) {
    const auto it = header_.glonassChannels.find(slot);
    if (it == header_.glonassChannels.end())
      header_.glonassChannels.emplace(slot, channel);
    else if (it->second != channel)
      throw Error("GLONASS SLOT / FRQ # of R" + std::to_string(slot) + " differs from " + name_, otherName);
  }
  for (const auto& shift : other.phaseShifts) header_.phaseShifts.insert(shift);
}

void RinexObsReader::resetFileState() {
  rinex2_ = false;
  timeSystem_ = 'G';
  rinex2Types_.clear();
  columns_.clear();
  sortedColumns_.clear();
  line_.clear();
  lineNumber_ = 0;
  haveLine_ = false;
  eof_ = false;
  recordLine_ = 0;
  lastTypesSystem_ = 0;
  expectedTypes_ = 0;
  announcedTypes_.clear();
  expectedGlonassSlots_ = 0;
}

// The next file of the list, its header read for its own columns; the joined header stays.
bool RinexObsReader::openNextFile() {
  if (nextFiles_.empty()) return false;
  const ObservationHeader joined = header_;
  name_ = nextFiles_.back();
  nextFiles_.pop_back();
  resetFileState();
  input_ = std::make_unique<RinexInput>(name_);
  in_ = &input_->stream();
  header_ = ObservationHeader{};
  readHeader();
  header_ = joined;
  joined_ = true;
  epochFromThisFile_ = false;
  return true;
}

}  // namespace slipguard::gnss
