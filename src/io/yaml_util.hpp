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
#include <sstream>
#include <string>
#include <vector>

#include "cdcr/model/robot.hpp"

namespace cdcr::io::detail {

/// Where a node came from, for messages "<source>:<line>: <path>: <what>".
struct Ctx {
  explicit Ctx(std::string src, std::vector<std::string> over = {}) : source(std::move(src)), overridden(std::move(over)) {}
  std::string source;
  std::vector<std::string> overridden;  ///< key paths set by --set: their nodes have no line
  [[noreturn]] void fail(const YAML::Node& at, const std::string& path, const std::string& what) const {
    for (const std::string& o : overridden)
      if (path == o || path.rfind(o + ".", 0) == 0 || path.rfind(o + "[", 0) == 0)
        throw InvalidParameter(fmt::format("--set {}: {}", path, what));
    failAt(at, path + ": " + what);
  }
  /// `message` already names its key path.
  [[noreturn]] void failAt(const YAML::Node& at, const std::string& message) const {
    const YAML::Mark mark = at.Mark();
    if (mark.line >= 0) throw InvalidParameter(fmt::format("{}:{}: {}", source, mark.line + 1, message));
    throw InvalidParameter(fmt::format("{}: {}", source, message));
  }
};

inline std::string describe(const YAML::Node& n) {
  if (n.IsScalar()) return fmt::format("'{}'", n.Scalar());
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

inline std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

inline double number(const Ctx& ctx, const YAML::Node& n, const std::string& path) {
  double v = 0.0;
  // A quoted scalar ("0.3") is text in YAML, not a number (its tag is "!", a plain one's "?").
  if (!n.IsScalar() || n.Tag() == "!" || !YAML::convert<double>::decode(n, v))
    ctx.fail(n, path, fmt::format("expected a number, got {}", describe(n)));
  if (!std::isfinite(v)) ctx.fail(n, path, fmt::format("expected a finite number, got {}", n.Scalar()));
  return v;
}

inline long integer(const Ctx& ctx, const YAML::Node& n, const std::string& path) {
  long v = 0;
  if (!n.IsScalar() || !YAML::convert<long>::decode(n, v))
    ctx.fail(n, path, fmt::format("expected a whole number, got {}", describe(n)));
  return v;
}

inline std::string text(const Ctx& ctx, const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) ctx.fail(n, path, fmt::format("expected text, got {}", describe(n)));
  return n.Scalar();
}

inline std::vector<double> numbers(const Ctx& ctx, const YAML::Node& n, const std::string& path) {
  if (!n.IsSequence()) ctx.fail(n, path, fmt::format("expected a list of numbers, got {}", describe(n)));
  std::vector<double> v;
  for (std::size_t i = 0; i < n.size(); ++i) v.push_back(number(ctx, n[i], fmt::format("{}[{}]", path, i)));
  return v;
}

/// Fails on the first key of `map` not in `allowed` (and if `map` is not a mapping).
inline void rejectUnknownKeys(const Ctx& ctx, const YAML::Node& map, const std::string& path,
                              const std::vector<std::string>& allowed) {
  if (!map.IsMap()) ctx.fail(map, path.empty() ? "(top level)" : path, fmt::format("expected a mapping, got {}", describe(map)));
  std::vector<std::string> seen;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) ctx.fail(kv.first, path.empty() ? "(top level)" : path, "keys must be plain names");
    const std::string key = kv.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      ctx.fail(kv.first, join(path, key), fmt::format("unknown key (expected one of: {})", fmt::join(allowed, ", ")));
    if (std::find(seen.begin(), seen.end(), key) != seen.end())
      ctx.fail(kv.first, join(path, key), "given twice");
    seen.push_back(key);
  }
}

/// The whole text of a regular file; `what` names it in the error ("robot file").
inline std::string readTextFile(const std::string& path, const char* what) {
  std::error_code ec;
  std::ifstream in(path);
  if (!std::filesystem::is_regular_file(path, ec) || !in) throw InvalidParameter(fmt::format("{}: cannot open {}", path, what));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A file named inside a YAML file: relative names are relative to that file's folder.
inline std::string resolvePath(const std::string& base_dir, const std::string& file) {
  const std::filesystem::path p(file);
  return p.is_absolute() || base_dir.empty() ? file : (std::filesystem::path(base_dir) / p).string();
}

/// Parses YAML text into a non-empty document; syntax errors are located InvalidParameters.
inline YAML::Node loadDocument(const std::string& text, const std::string& source, const char* what) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InvalidParameter(fmt::format("{}:{}: YAML syntax error: {}", source, e.mark.line + 1, e.msg));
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
    throw InvalidParameter(fmt::format("{}:{}: {}", source, e.mark.line + 1, e.msg));
  }
}

}  // namespace cdcr::io::detail
