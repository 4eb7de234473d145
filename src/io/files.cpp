#include "cdcr/io/files.hpp"

#include "cdcr/io/input_file.hpp"
#include "cdcr/io/number.hpp"

#include <fmt/format.h>
#include <fcntl.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace cdcr::io {
namespace fs = std::filesystem;

int CsvData::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

namespace {

std::vector<std::string> splitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    std::string cell = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto a = cell.find_first_not_of(" \t\r"), b = cell.find_last_not_of(" \t\r");
    cells.push_back(a == std::string::npos ? "" : cell.substr(a, b - a + 1));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

}  // namespace

CsvData parseCsv(const std::string& text, const std::string& path) {
  requireText(text, path);  // files are checked when read; text from elsewhere here
  CsvData data;
  std::size_t pos = 0;
  int lineno = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::string line = text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
    pos = nl == std::string::npos ? text.size() : nl + 1;
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[line.find_first_not_of(" \t")] == '#') continue;
    const std::vector<std::string> cells = splitCells(line);
    if (data.header.empty()) {
      for (std::size_t j = 0; j < cells.size(); ++j) {
        if (cells[j].empty()) throw InvalidParameter(fmt::format("{}:{}: column {} of the header has no name", path, lineno, j + 1));
        for (std::size_t i = 0; i < j; ++i)
          if (cells[i] == cells[j])
            throw InvalidParameter(fmt::format("{}: column {} appears twice", path,
                                               quotedName(cells[j]) == cells[j] ? "'" + cells[j] + "'" : quotedName(cells[j])));
      }
      data.header = cells;
      data.columns.assign(cells.size(), {});
      continue;
    }
    if (cells.size() != data.header.size())
      throw InvalidParameter(
          fmt::format("{}:{}: expected {} values (as in the header), got {}", path, lineno, data.header.size(), cells.size()));
    for (std::size_t j = 0; j < cells.size(); ++j) {
      double v = 0;
      if (parseNumber(cells[j], v) != NumberStatus::Ok)
        throw InvalidParameter(fmt::format("{}:{}: column {}: {} is not a finite number", path, lineno, quotedName(data.header[j]),
                                           fmt::format("'{}'", shortText(cells[j], 80))));
      data.columns[j].push_back(v);
    }
  }
  if (data.header.empty()) throw InvalidParameter(fmt::format("{}: empty CSV file (no header)", path));
  if (data.columns.front().empty()) throw InvalidParameter(fmt::format("{}: CSV file has a header but no rows", path));
  return data;
}

CsvData readCsv(const std::string& path) { return parseCsv(readInputFile(path, "CSV file"), path); }

// Every value in its shortest form that reads back as the same double (std::to_chars without
// a precision: Steele & White's / Ryu's round-trip guarantee, C++17 [charconv]): exact, like
// 17 significant digits, in a quarter of the instructions (0.089999999999999997 is written 0.09).
std::string formatCsv(const Table& table) {
  std::string out;
  out.reserve(static_cast<std::size_t>(table.values.size()) * 20 + 64 * table.names.size());
  for (std::size_t j = 0; j < table.names.size(); ++j) out += (j ? "," : "") + table.names[j];
  out += "\n";
  char cell[32];
  for (Eigen::Index i = 0; i < table.values.rows(); ++i) {
    for (Eigen::Index j = 0; j < table.values.cols(); ++j) {
      if (j) out += ',';
      const std::to_chars_result r = std::to_chars(cell, cell + sizeof cell, table.values(i, j));
      out.append(cell, r.ptr);
    }
    out += '\n';
  }
  return out;
}

void writeFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::pair<fs::path, fs::path>> staged;  // (temporary, target)
  auto cleanup = [&] {
    std::error_code ec;
    for (const auto& [tmp, target] : staged) fs::remove(tmp, ec);
  };
  try {
    for (const auto& [path, content] : files) {
      const fs::path target(path);
      if (target.has_parent_path()) fs::create_directories(target.parent_path());
      const fs::path tmp = target.parent_path() / fmt::format(".{}.tmp.{}", target.filename().string(), ::getpid());
      staged.emplace_back(tmp, target);
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      out << content;
      out.close();
      if (!out) throw std::runtime_error(fmt::format("{}: write failed", tmp.string()));
      // On disk before it takes the target's name, so a crash never leaves a truncated file.
      const int fd = ::open(tmp.c_str(), O_RDONLY);
      if (fd < 0 || ::fsync(fd) != 0) {
        if (fd >= 0) ::close(fd);
        throw std::runtime_error(fmt::format("{}: fsync failed", tmp.string()));
      }
      ::close(fd);
    }
  } catch (const std::exception& e) {
    cleanup();
    throw std::runtime_error(fmt::format("writing results: {}", e.what()));
  }
  // All complete: rename in the given order (callers put the summary last). If a rename
  // fails, the files of this batch already renamed are removed, so no mixed set remains.
  std::size_t renamed = 0;
  try {
    for (; renamed < staged.size(); ++renamed) fs::rename(staged[renamed].first, staged[renamed].second);
  } catch (const std::exception& e) {
    std::error_code ec;
    for (std::size_t i = 0; i < renamed; ++i) fs::remove(staged[i].second, ec);
    for (std::size_t i = renamed; i < staged.size(); ++i) fs::remove(staged[i].first, ec);
    throw std::runtime_error(fmt::format("writing results: {}", e.what()));
  }
}

}  // namespace cdcr::io
