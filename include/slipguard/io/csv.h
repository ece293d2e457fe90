#pragma once
// Streaming CSV reader for the project's formats: a header row naming the columns, `#` comment
// lines, comma-separated fields. Every row remembers its line number for error messages.
#include "slipguard/core/time.h"

#include <cstddef>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace slipguard::io {

class CsvReader {
 public:
  /// Opens `path` and reads its header row (the first line that is neither empty nor a comment).
  /// Throws slipguard::Error if the file cannot be opened or has no header.
  explicit CsvReader(const std::string& path);

  const std::vector<std::string>& header() const { return header_; }
  /// Index of a column by name; throws slipguard::Error naming the file if it is missing.
  std::size_t column(const std::string& name) const;
  std::optional<std::size_t> findColumn(const std::string& name) const;

  /// Reads the next data row into `fields`; false at end of file. Comment and blank lines are
  /// skipped. A row whose field count differs from the header throws with its line number.
  bool next(std::vector<std::string>& fields);
  long lineNumber() const { return line_; }
  /// Nothing but blank and comment lines is left (e.g. after a row that failed: was it the last?).
  bool atEnd();
  /// Bytes of the file read so far (for progress reports).
  std::size_t bytesRead();
  const std::string& path() const { return path_; }

  /// Parses a field as a double; throws slipguard::Error with file, line and column on
  /// anything that is not a finite number.
  double number(const std::vector<std::string>& fields, std::size_t col) const;
  /// Parses a `gpst` field (seconds since the GPS epoch, exact to the microsecond); throws
  /// slipguard::Error with file and line on anything else.
  GpsTime time(const std::vector<std::string>& fields, std::size_t col) const;

 private:
  std::string path_;
  std::ifstream in_;
  std::vector<std::string> header_;
  long line_ = 0;
};

/// Splits one line on commas, trimming spaces around each field.
std::vector<std::string> splitCsvLine(const std::string& line);
/// Parses a double strictly (the whole text must be a number); nullopt otherwise.
std::optional<double> parseDouble(const std::string& text);

}  // namespace slipguard::io
