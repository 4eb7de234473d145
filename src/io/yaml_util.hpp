// Internal helpers shared by the YAML loaders: strict key checking and error messages
// that carry the source, the line and the key path.
#pragma once

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "cdcr/io/input_file.hpp"
#include "cdcr/io/number.hpp"
#include "cdcr/model/robot.hpp"

namespace cdcr::io::detail {

/// Where a node came from, for messages "<source>:<line>: <path>: <what>".
struct Ctx {
  explicit Ctx(std::string src, std::vector<std::string> over = {}) : source(std::move(src)), overridden(std::move(over)) {}
  std::string source;
  std::vector<std::string> overridden;  ///< key paths set by --set: their nodes have no line
  /// A `what` that is already a whole message of this file (a helper inside a try block
  /// failed with its own location or --set prefix) is passed on unchanged: no location twice.
  [[noreturn]] void fail(const YAML::Node& at, const std::string& path, const std::string& what) const {
    if (what.rfind(source + ":", 0) == 0 || what.rfind("--set ", 0) == 0) throw InvalidParameter(printable(what));
    for (const std::string& o : overridden)
      if (path == o || path.rfind(o + ".", 0) == 0 || path.rfind(o + "[", 0) == 0)
        throw InvalidParameter(printable(fmt::format("--set {}: {}", path, what)));
    failAt(at, path + ": " + what);
  }
  /// `message` already names its key path. A message already located in this source (it
  /// starts with "<source>:") is passed on unchanged, so no location is ever repeated. Keys
  /// and values quoted in it are the input's own bytes (a YAML escape can make a key of any
  /// bytes): the message is made printable() here, for every loader.
  [[noreturn]] void failAt(const YAML::Node& at, const std::string& message) const {
    if (message.rfind(source + ":", 0) == 0) throw InvalidParameter(printable(message));
    const YAML::Mark mark = at.Mark();
    if (mark.line >= 0) throw InvalidParameter(printable(fmt::format("{}:{}: {}", source, mark.line + 1, message)));
    throw InvalidParameter(printable(fmt::format("{}: {}", source, message)));
  }
};

inline std::string describe(const YAML::Node& n) {
  if (n.IsScalar()) {
    const std::string& v = n.Scalar();
    if (invalidUtf8(v) != std::string::npos || v.find('\0') != std::string::npos)
      return fmt::format("{} bytes that are not text", v.size());
    return fmt::format("'{}'", shortText(v, 80));
  }
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

inline std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

// A scalar that may be read as a number: plain (tag "?"), or explicitly tagged !!float or
// !!int. A quoted one ("0.3", tag "!") and one tagged !!str are text.
inline bool numericScalar(const YAML::Node& n) {
  return n.IsScalar() && (n.Tag() == "?" || n.Tag() == "tag:yaml.org,2002:float" || n.Tag() == "tag:yaml.org,2002:int");
}

/// A finite number, parsed by io::parseNumber (the parser of every input).
inline double number(const Ctx& ctx, const YAML::Node& n, const std::string& path) {
  if (!numericScalar(n)) ctx.fail(n, path, fmt::format("expected a number, got {}", describe(n)));
  double v = 0.0;
  const NumberStatus s = parseNumber(n.Scalar(), v);
  if (s != NumberStatus::Ok)
    ctx.fail(n, path, s == NumberStatus::NotANumber ? fmt::format("expected a number, got {}", describe(n)) : numberProblem(s, n.Scalar()));
  return v;
}

/// A number or an infinity in YAML's spelling (.inf, +.inf, -.inf; also .Inf and .INF, the
/// YAML 1.2 core schema's): for bounds that are unbounded by default (controller.u_min and
/// u_max), so that inputs/ can write them out. Every other text, NaN included, as number().
inline double numberOrInfinity(const Ctx& ctx, const YAML::Node& n, const std::string& path) {
  if (numericScalar(n)) {
    std::string_view s = n.Scalar();
    const bool negative = !s.empty() && s[0] == '-';
    if (!s.empty() && (s[0] == '-' || s[0] == '+')) s.remove_prefix(1);
    if (s == ".inf" || s == ".Inf" || s == ".INF")
      return negative ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  }
  return number(ctx, n, path);
}

/// A whole number (io::parseWholeNumber).
inline long integer(const Ctx& ctx, const YAML::Node& n, const std::string& path) {
  long v = 0;
  if (!numericScalar(n) || parseWholeNumber(n.Scalar(), v) != NumberStatus::Ok)
    ctx.fail(n, path, fmt::format("expected a whole number, got {}", describe(n)));
  return v;
}

/// A whole number in [lo, hi] (for fields narrowed to int or unsigned).
inline long integerIn(const Ctx& ctx, const YAML::Node& n, const std::string& path, long lo, long hi) {
  const long v = integer(ctx, n, path);
  if (v < lo || v > hi) ctx.fail(n, path, fmt::format("must be in [{}, {}], got {}", lo, hi, v));
  return v;
}

/// Text: a scalar of valid UTF-8 without NUL characters (YAML escapes such as "\0" or a lone
/// "\uD800" could otherwise put them in).
inline std::string text(const Ctx& ctx, const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) ctx.fail(n, path, fmt::format("expected text, got {}", describe(n)));
  try {
    requireText(n.Scalar(), "text");
  } catch (const InvalidParameter& e) {
    ctx.fail(n, path, std::string(e.what()).substr(6));
  }
  return n.Scalar();
}

inline std::vector<double> numbers(const Ctx& ctx, const YAML::Node& n, const std::string& path) {
  if (!n.IsSequence()) ctx.fail(n, path, fmt::format("expected a list of numbers, got {}", describe(n)));
  std::vector<double> v;
  for (std::size_t i = 0; i < n.size(); ++i) v.push_back(number(ctx, n[i], fmt::format("{}[{}]", path, i)));
  return v;
}

/// `map[key] = value` unless the map gives the key: a default written out (inputs/ of a run).
inline void fillDefault(YAML::Node& map, const char* key, const YAML::Node& value) {
  if (!map[key]) map[key] = value;
}
inline void fillDefault(YAML::Node& map, const char* key, const std::string& value) {
  if (!map[key]) map[key] = value;
}

/// A list of scalars written in flow style ([a, b]).
inline YAML::Node flowSequence(const std::vector<std::string>& items) {
  YAML::Node seq(YAML::NodeType::Sequence);
  seq.SetStyle(YAML::EmitterStyle::Flow);
  for (const std::string& i : items) seq.push_back(i);
  return seq;
}

/// The shortest text that reads back as the same double (fmt's default).
inline std::string shortestText(double v) { return fmt::format("{}", v); }

/// Fails on the first key of `map` not in `allowed` (and if `map` is not a mapping).
inline void rejectUnknownKeys(const Ctx& ctx, const YAML::Node& map, const std::string& path, const std::vector<std::string>& allowed) {
  if (!map.IsMap()) ctx.fail(map, path.empty() ? "(top level)" : path, fmt::format("expected a mapping, got {}", describe(map)));
  std::vector<std::string> seen;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) ctx.fail(kv.first, path.empty() ? "(top level)" : path, "keys must be plain names");
    const std::string key = kv.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      ctx.fail(kv.first, join(path, quotedName(key)), fmt::format("unknown key (expected one of: {})", fmt::join(allowed, ", ")));
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) ctx.fail(kv.first, join(path, quotedName(key)), "given twice");
    seen.push_back(key);
  }
}

/// The whole text of an input file (io::readInputFile: a regular file, size-limited, read
/// once, UTF-8); `what` names it in the error ("robot file").
inline std::string readTextFile(const std::string& path, const char* what) { return readInputFile(path, what); }

/// A file named inside a YAML file: relative names are relative to that file's folder.
inline std::string resolvePath(const std::string& base_dir, const std::string& file) {
  const std::filesystem::path p(file);
  return p.is_absolute() || base_dir.empty() ? file : (std::filesystem::path(base_dir) / p).string();
}

/// Parses YAML text into a non-empty document; syntax errors are located InvalidParameters.
inline YAML::Node loadDocument(const std::string& text, const std::string& source, const char* what) {
  requireText(text, source);  // files are checked when read; text from elsewhere here
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InvalidParameter(printable(fmt::format("{}:{}: YAML syntax error: {}", source, e.mark.line + 1, e.msg)));
  }
  if (!root || root.IsNull()) throw InvalidParameter(fmt::format("{}: empty {}", source, what));
  return root;
}

/// Runs `parse`, turning any yaml-cpp exception (a shape no check anticipated) into a
/// located input error.
template <class F>
auto locatedYamlErrors(const std::string& source, F&& parse) {
  try {
    return parse();
  } catch (const YAML::Exception& e) {
    throw InvalidParameter(printable(fmt::format("{}:{}: {}", source, e.mark.line + 1, e.msg)));
  }
}

}  // namespace cdcr::io::detail
