// cdcr rerun: the plan of a run folder and the comparison of two run folders.
#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "cdcr/errors.hpp"
#include "cdcr/io/files.hpp"
#include "cdcr/io/input_file.hpp"
#include "cdcr/io/number.hpp"
#include "cdcr/io/output_dir.hpp"
#include "cdcr/io/provenance.hpp"

namespace cdcr::io {

namespace fs = std::filesystem;

namespace {

// Values that measure time, not results: never compared.
const std::set<std::string> kTimingNames = {"wall_time", "wall_time_s", "build_time", "evaluations_per_second", "simulations_per_second"};

std::string slurp(const fs::path& p, bool& ok) {
  std::ifstream in(p, std::ios::binary);
  ok = static_cast<bool>(in);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t nl = text.find('\n', start);
    lines.push_back(text.substr(start, nl == std::string::npos ? std::string::npos : nl - start));
    if (nl == std::string::npos) break;
    start = nl + 1;
  }
  return lines;
}

// Cells of one CSV line; quoted cells (labels with commas) keep their quotes.
std::vector<std::string> splitCells(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    if (c == ',' && !quoted)
      cells.emplace_back();
    else
      cells.back() += c;
  }
  return cells;
}

struct Difference {
  std::string column;
  long sample = -1;
  std::string old_value, new_value;
};

// Two cells that are the same double in different spellings ("0.089999999999999997" of a
// folder written with 17 digits and "0.09" in the shortest form) are equal: the values
// compared, bit for bit, not their text. -0 and 0 differ.
bool sameNumber(const std::string& a, const std::string& b) {
  double x = 0, y = 0;
  if (parseNumber(a, x) != NumberStatus::Ok || parseNumber(b, y) != NumberStatus::Ok) return false;
  return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y);
}

bool compareCsv(const std::string& a, const std::string& b, Difference& d) {
  const std::vector<std::string> la = splitLines(a), lb = splitLines(b);
  if (la.empty() || lb.empty()) {
    d = {"", -1, fmt::format("{} lines", la.size()), fmt::format("{} lines", lb.size())};
    return la.size() == lb.size();
  }
  const std::vector<std::string> ha = splitCells(la[0]), hb = splitCells(lb[0]);
  if (ha != hb) {
    d = {"(header)", -1, la[0], lb[0]};
    return false;
  }
  std::vector<std::vector<std::string>> ra, rb;
  for (std::size_t i = 1; i < la.size(); ++i) ra.push_back(splitCells(la[i]));
  for (std::size_t i = 1; i < lb.size(); ++i) rb.push_back(splitCells(lb[i]));
  // Column by column, the first differing sample of the first differing column.
  for (std::size_t c = 0; c < ha.size(); ++c) {
    if (kTimingNames.count(ha[c])) continue;
    for (std::size_t i = 0; i < std::max(ra.size(), rb.size()); ++i) {
      const std::string va = i < ra.size() && c < ra[i].size() ? ra[i][c] : "(missing)";
      const std::string vb = i < rb.size() && c < rb[i].size() ? rb[i][c] : "(missing)";
      if (va != vb && !sameNumber(va, vb)) {
        d = {ha[c], static_cast<long>(i + 1), va, vb};
        return false;
      }
    }
  }
  return true;
}

bool compareJson(const nlohmann::json& a, const nlohmann::json& b, const std::string& path, Difference& d) {
  if (a.is_object() && b.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      if (kTimingNames.count(it.key())) continue;
      const std::string p = path.empty() ? it.key() : path + "." + it.key();
      if (!b.contains(it.key())) {
        d = {p, -1, it.value().dump(), "(missing)"};
        return false;
      }
      if (!compareJson(it.value(), b[it.key()], p, d)) return false;
    }
    for (auto it = b.begin(); it != b.end(); ++it)
      if (!kTimingNames.count(it.key()) && !a.contains(it.key())) {
        d = {path.empty() ? it.key() : path + "." + it.key(), -1, "(missing)", it.value().dump()};
        return false;
      }
    return true;
  }
  if (a.is_array() && b.is_array() && a.size() == b.size()) {
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!compareJson(a[i], b[i], fmt::format("{}[{}]", path, i), d)) return false;
    return true;
  }
  // Numbers: the parsed doubles (the writers print 17 significant digits: exact).
  if (a != b) {
    d = {path, -1, a.dump(), b.dump()};
    return false;
  }
  return true;
}

// tuned/ and tuned_compare.yaml of a tuning run, or of a tuning campaign's points (runs/<index>/...),
// name the scenario files by absolute path.
bool skippedFile(const std::string& rel) {
  const std::size_t slash = rel.rfind('/');
  const std::string name = slash == std::string::npos ? rel : rel.substr(slash + 1);
  return rel == "provenance.json" || name == "tuned_compare.yaml" || rel.rfind("tuned/", 0) == 0 ||
         rel.find("/tuned/") != std::string::npos;
}

}  // namespace

RerunPlan loadRerunPlan(const std::string& dir) {
  const fs::path p = fs::path(dir) / "provenance.json";
  std::error_code ec;
  if (!fs::is_regular_file(p, ec))
    throw InvalidParameter(fmt::format("{}: no provenance.json: not a run folder of this cdcr (nothing to run again)", dir));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(readInputFile(p.string(), "provenance file"));
  } catch (const nlohmann::json::exception& e) {
    throw InvalidParameter(fmt::format("{}: not JSON: {}", p.string(), e.what()));
  }
  RerunPlan plan;
  if (!j.is_object() || !j.contains("rerun") || !j["rerun"].is_array() || j["rerun"].empty())
    throw InvalidParameter(fmt::format("{}: rerun: missing (the arguments that run the folder's inputs again)", p.string()));
  for (const auto& a : j["rerun"]) {
    if (!a.is_string()) throw InvalidParameter(fmt::format("{}: rerun: expected a list of strings", p.string()));
    plan.args.push_back(a.get<std::string>());
  }
  plan.command = plan.args.front();
  return plan;
}

FolderDiff compareRunFolders(const std::string& old_dir, const std::string& new_dir) {
  FolderDiff out;
  bool ok = false;
  const std::string listing = slurp(fs::path(old_dir) / kRunMarker, ok);
  if (!ok) throw InvalidParameter(fmt::format("{}: no {}: not a complete run folder", old_dir, kRunMarker));
  std::vector<std::string> files;
  for (const std::string& line : splitLines(listing))
    if (!line.empty() && line[0] != '#') files.push_back(line);
  bool ok_new = false;
  const std::string new_listing = slurp(fs::path(new_dir) / kRunMarker, ok_new);
  std::set<std::string> written;  // the new run's files (a stray file in new_dir is not one)
  for (const std::string& line : splitLines(new_listing))
    if (!line.empty() && line[0] != '#') written.insert(line);
  // The results first, then the inputs they were made from.
  std::stable_partition(files.begin(), files.end(), [](const std::string& f) { return f.rfind("inputs/", 0) != 0; });
  for (const std::string& rel : files) {
    if (skippedFile(rel)) {
      out.skipped.push_back(rel == "provenance.json" ? rel + " (differs by construction: times, command line)"
                                                     : rel + " (names the input files by absolute path; its gains are best.json's)");
      continue;
    }
    out.compared.push_back(rel);
    bool ok_a = false, ok_b = false;
    const std::string a = slurp(fs::path(old_dir) / rel, ok_a);
    const std::string b = written.count(rel) ? slurp(fs::path(new_dir) / rel, ok_b) : std::string();
    Difference d;
    bool same = true;
    if (!ok_a || !ok_b) {
      same = ok_a == ok_b;
      d = {"", -1, ok_a ? "present" : "missing", ok_b ? "present" : "missing"};
    } else if (a == b) {
      same = true;
    } else if (fs::path(rel).extension() == ".csv") {
      same = compareCsv(a, b, d);
    } else if (fs::path(rel).extension() == ".json") {
      try {
        same = compareJson(nlohmann::json::parse(a), nlohmann::json::parse(b), "", d);
      } catch (const nlohmann::json::exception&) {
        same = false;
        d = {"", -1, "", ""};
      }
    } else {
      same = false;
      const std::vector<std::string> la = splitLines(a), lb = splitLines(b);
      std::size_t i = 0;
      while (i < la.size() && i < lb.size() && la[i] == lb[i]) ++i;
      d = {"(line)", static_cast<long>(i + 1), i < la.size() ? la[i] : "(end)", i < lb.size() ? lb[i] : "(end)"};
    }
    if (same) continue;
    out.differing.push_back(rel);
    if (out.equal) {
      out.equal = false;
      out.file = rel;
      out.column = d.column;
      out.sample = d.sample;
      out.old_value = d.old_value;
      out.new_value = d.new_value;
    }
  }
  // A file the new run wrote that the old one did not.
  for (const std::string& line : written)
    if (std::find(files.begin(), files.end(), line) == files.end()) {
      out.differing.push_back(line);
      if (out.equal) {
        out.equal = false;
        out.file = line;
        out.old_value = "missing";
        out.new_value = "present";
      }
    }
  return out;
}

}  // namespace cdcr::io
