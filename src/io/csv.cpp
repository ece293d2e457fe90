#include "slipguard/io/csv.h"

#include "slipguard/core/error.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace slipguard::io {
namespace {
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}
bool isSkippable(const std::string& line) {
  const std::string t = trim(line);
  return t.empty() || t[0] == '#';
}
}  // namespace

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

std::optional<double> parseDouble(const std::string& text) {
  if (text.empty()) return std::nullopt;
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(begin, &end);
  if (end == begin || errno == ERANGE) return std::nullopt;
  while (*end == ' ' || *end == '\t' || *end == '\r') ++end;
  if (*end != '\0') return std::nullopt;
  return value;
}

CsvReader::CsvReader(const std::string& path) : path_(path), in_(path) {
  if (!in_) throw Error("cannot open file", path);
  std::string line;
  while (std::getline(in_, line)) {
    ++line_;
    if (isSkippable(line)) continue;
    header_ = splitCsvLine(line);
    return;
  }
  throw Error("empty file: expected a CSV header row", path);
}

std::optional<std::size_t> CsvReader::findColumn(const std::string& name) const {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return i;
  return std::nullopt;
}

std::size_t CsvReader::column(const std::string& name) const {
  if (auto i = findColumn(name)) return *i;
  throw Error("missing column '" + name + "' in the header", path_);
}

bool CsvReader::next(std::vector<std::string>& fields) {
  std::string line;
  while (std::getline(in_, line)) {
    ++line_;
    if (isSkippable(line)) continue;
    fields = splitCsvLine(line);
    if (fields.size() != header_.size())
      throw Error("expected " + std::to_string(header_.size()) + " fields, found " + std::to_string(fields.size()),
                  path_, line_);
    return true;
  }
  return false;
}

bool CsvReader::atEnd() {
  std::string line;
  while (std::getline(in_, line)) {
    ++line_;
    if (!isSkippable(line)) return false;
  }
  return true;
}

double CsvReader::number(const std::vector<std::string>& fields, std::size_t col) const {
  const auto v = parseDouble(fields.at(col));
  if (!v || !std::isfinite(*v))
    throw Error("column '" + header_.at(col) + "': expected a finite number, got '" + fields.at(col) + "'", path_,
                line_);
  return *v;
}

GpsTime CsvReader::time(const std::vector<std::string>& fields, std::size_t col) const {
  try {
    return GpsTime::parse(fields.at(col));
  } catch (const Error& e) {
    throw Error("column '" + header_.at(col) + "': " + e.message(), path_, line_);
  }
}

std::size_t CsvReader::bytesRead() {
  const auto pos = in_.tellg();
  return pos < 0 ? 0 : static_cast<std::size_t>(pos);
}

}  // namespace slipguard::io
