// Reading CSV inputs and writing result files atomically.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "cdcr/simulation/simulate.hpp"

namespace cdcr::io {

/// A numeric CSV file: a header row of names, then rows of numbers.
struct CsvData {
  std::vector<std::string> header;
  std::vector<std::vector<double>> columns;  ///< columns[j][i]: row i of column j
  /// Index of the column `name`, or -1.
  int column(const std::string& name) const;
};

/// Reads a CSV file (io::readInputFile: a regular file of limited size); throws
/// InvalidParameter "<path>:<line>: ..." for an unreadable file, a header with an empty or
/// repeated name, a ragged row or a cell that is not a finite number (io::parseNumber).
CsvData readCsv(const std::string& path);

/// The same from the file's text; `path` names it in the messages.
CsvData parseCsv(const std::string& text, const std::string& path);

/// The table as CSV text: a header, then one row per sample with 17 significant digits
/// (doubles round-trip exactly).
std::string formatCsv(const Table& table);

/// Writes every (path, content) pair so that no file is ever half-written: each goes to a
/// temporary file beside its target first, and only when all are complete are they renamed
/// into place. Creates the parent folder if needed. Throws std::runtime_error on failure,
/// leaving no temporary file behind.
void writeFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace cdcr::io
