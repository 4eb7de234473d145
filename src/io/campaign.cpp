// Campaigns: the file loader, the point generator and the in-process runner (docs/campaigns.md).
#include "cdcr/io/campaign.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "cdcr/io/comparison.hpp"
#include "cdcr/io/files.hpp"
#include "cdcr/io/geometry_json.hpp"
#include "cdcr/io/output_dir.hpp"
#include "cdcr/io/results.hpp"
#include "cdcr/io/robot_yaml.hpp"
#include "cdcr/io/status.hpp"
#include "cdcr/io/track_file.hpp"
#include "cdcr/simulation/metrics.hpp"
#include "yaml_util.hpp"

namespace cdcr::io {

const char* toString(CampaignCommand command) {
  switch (command) {
    case CampaignCommand::Simulate: return "simulate";
    case CampaignCommand::Compare: return "compare";
    case CampaignCommand::Track: return "track";
    case CampaignCommand::Tune: return "tune";
  }
  return "?";
}

namespace campaign_detail {

double uniform01(std::uint64_t seed, std::uint64_t index, std::uint64_t stream) {
  const std::uint64_t h = splitmix64(splitmix64(splitmix64(seed) ^ index) ^ (stream * 0xD1B54A32D192ED03ULL));
  return (static_cast<double>(h >> 11) + 0.5) * 0x1.0p-53;  // the midpoints of 2^53 cells: never 0 or 1
}

double normalQuantile(double p) {
  // P. J. Acklam, "An algorithm for computing the inverse normal cumulative distribution
  // function" (2003): relative error below 1.15e-9, then one Halley step.
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02, 6.680131188771972e+01,
                             -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00, 3.754408661907416e+00};
  const double plow = 0.02425;
  double x = 0;
  if (p < plow) {
    const double q = std::sqrt(-2 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) / ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else if (p <= 1 - plow) {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  } else {
    const double q = std::sqrt(-2 * std::log1p(-p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) / ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  // Halley: e = Phi(x) - p, u = e sqrt(2 pi) exp(x^2 / 2), x -= u / (1 + x u / 2).
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2 * M_PI) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

std::vector<long> strataPermutation(std::uint64_t seed, std::uint64_t key, long n) {
  std::vector<long> perm(static_cast<std::size_t>(n));
  for (long i = 0; i < n; ++i) perm[static_cast<std::size_t>(i)] = i;
  const std::uint64_t s = splitmix64(seed ^ 0x4C48532D5045524DULL);  // the permutations' own stream ("LHS-PERM")
  for (long i = n - 1; i > 0; --i) {
    const std::uint64_t h = splitmix64(splitmix64(s ^ key) ^ static_cast<std::uint64_t>(i));
    const auto j = static_cast<long>(h % static_cast<std::uint64_t>(i + 1));  // in [0, i]; bias below n / 2^64
    std::swap(perm[static_cast<std::size_t>(i)], perm[static_cast<std::size_t>(j)]);
  }
  return perm;
}

}  // namespace campaign_detail

namespace campaign_impl {

using namespace detail;
namespace cfs = std::filesystem;
using campaign_detail::normalQuantile;
using campaign_detail::uniform01;

const std::vector<std::string> kCampaignKeys = {"command", "base", "keep", "set", "grid", "random", "latin_hypercube"};

/// What the base of a campaign of `command` is.
const char* baseKind(CampaignCommand command) {
  switch (command) {
    case CampaignCommand::Simulate: return "scenario file";
    case CampaignCommand::Compare: return "comparison file";
    case CampaignCommand::Track: return "tracking file";
    case CampaignCommand::Tune: return "tuning file";
  }
  return "?";
}

/// The file under inputs/base/ that the base is resolved to.
const char* baseStem(CampaignCommand command) {
  switch (command) {
    case CampaignCommand::Simulate: return "scenario";
    case CampaignCommand::Compare: return "comparison";
    case CampaignCommand::Track: return "track";
    case CampaignCommand::Tune: return "tuning";
  }
  return "?";
}
constexpr long kMaxPoints = 10000000;  // 1e7 points: beyond any study on local cores; the strata of a Latin hypercube stay in memory

/// The YAML text of a grid value, as --set reads it back (a quoted scalar stays text).
std::string valueText(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow;
  if (n.IsScalar() && n.Tag() == "!")
    e << YAML::DoubleQuoted << n.Scalar();
  else
    e << n;
  return e.c_str();
}

/// The node at a key path of the --set syntax, or an undefined node.
YAML::Node nodeAt(const YAML::Node& root, const std::string& path) {
  YAML::Node cur;
  cur.reset(root);
  std::size_t pos = 0;
  while (pos < path.size()) {
    const std::size_t dot = path.find('.', pos);
    const std::string token = path.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos);
    pos = dot == std::string::npos ? path.size() : dot + 1;
    const std::size_t br = token.find('[');
    const std::string key = token.substr(0, br);
    if (!cur.IsMap() || !cur[key]) return YAML::Node(YAML::NodeType::Undefined);
    YAML::Node next = cur[key];
    cur.reset(next);
    for (std::size_t b = br; b != std::string::npos; b = token.find('[', b + 1)) {
      const std::size_t close = token.find(']', b);
      const std::string digits = close == std::string::npos ? "" : token.substr(b + 1, close - b - 1);
      if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos)
        return YAML::Node(YAML::NodeType::Undefined);
      const std::size_t idx = std::stoul(digits);
      if (!cur.IsSequence() || idx >= cur.size()) return YAML::Node(YAML::NodeType::Undefined);
      YAML::Node elem = cur[idx];
      cur.reset(elem);
    }
  }
  return cur;
}

/// A key path as --set accepts it: names of [A-Za-z0-9_-] separated by '.', each followed by
/// any number of [digits]; none empty.
void checkKeyPath(const Ctx& ctx, const YAML::Node& at, const std::string& where, const std::string& path) {
  bool ok = !path.empty() && path.size() <= 1000;
  std::size_t i = 0;
  while (ok && i < path.size()) {
    const std::size_t start = i;
    while (i < path.size() && (std::isalnum(static_cast<unsigned char>(path[i])) || path[i] == '_' || path[i] == '-')) ++i;
    ok = i > start;
    while (ok && i < path.size() && path[i] == '[') {
      const std::size_t digits = ++i;
      while (i < path.size() && std::isdigit(static_cast<unsigned char>(path[i]))) ++i;
      ok = i > digits && i - digits <= 9 && i < path.size() && path[i] == ']';
      ++i;
    }
    if (ok && i < path.size()) ok = path[i++] == '.' && i < path.size();
  }
  if (!ok)
    ctx.fail(at, where,
             fmt::format("{} is not a key path (names of letters, digits, _ and -, separated by '.', with [i] for list elements)",
                         quotedName(path)));
}

bool underRobot(const std::string& path) { return path.rfind("robot.", 0) == 0 || path.rfind("robot[", 0) == 0; }

CampaignDistribution parseDistribution(const Ctx& ctx, const YAML::Node& n, const std::string& path) {
  if (!n.IsMap() || n.size() != 1)
    ctx.fail(n, path,
             fmt::format("expected one of {{relative: r}}, {{uniform: [a, b]}}, {{normal: [mean, sd]}}, {{log_uniform: [a, b]}}, got {}",
                         describe(n)));
  const std::string kind = n.begin()->first.Scalar();
  const YAML::Node v = n.begin()->second;
  const std::string vpath = join(path, quotedName(kind));
  CampaignDistribution d;
  auto pair = [&](const char* what) {
    const std::vector<double> p = numbers(ctx, v, vpath);
    if (p.size() != 2) ctx.fail(v, vpath, fmt::format("expected [{}], got {} values", what, p.size()));
    d.a = p[0];
    d.b = p[1];
  };
  if (kind == "relative") {
    d.kind = CampaignDistribution::Kind::Relative;
    d.a = number(ctx, v, vpath);
    if (!(d.a > 0)) ctx.fail(v, vpath, fmt::format("must be > 0 (a fraction of the base value), got {}", d.a));
  } else if (kind == "uniform") {
    d.kind = CampaignDistribution::Kind::Uniform;
    pair("a, b");
    if (!(d.a < d.b)) ctx.fail(v, vpath, fmt::format("expected a < b, got [{}, {}]", d.a, d.b));
  } else if (kind == "normal") {
    d.kind = CampaignDistribution::Kind::Normal;
    pair("mean, sd");
    if (!(d.b > 0)) ctx.fail(v, vpath, fmt::format("the standard deviation must be > 0, got {}", d.b));
  } else if (kind == "log_uniform") {
    d.kind = CampaignDistribution::Kind::LogUniform;
    pair("a, b");
    if (!(d.a > 0 && d.a < d.b)) ctx.fail(v, vpath, fmt::format("expected 0 < a < b, got [{}, {}]", d.a, d.b));
  } else {
    ctx.fail(n.begin()->first, vpath, "unknown distribution (expected relative, uniform, normal or log_uniform)");
  }
  return d;
}

/// The base file's tree as the points see it before their own values: robot written out
/// when needed, then `set`.
YAML::Node baseTree(const CampaignSpec& spec) {
  YAML::Node root = loadDocument(readTextFile(spec.base, baseKind(spec.command)), spec.base, baseKind(spec.command));
  if (!spec.robot_override.empty()) applyOverride(root, spec.robot_override);
  for (const std::string& s : spec.set) applyOverride(root, s);
  return root;
}

/// robot_override, then set: what every point applies before its own values.
std::vector<std::string> fixedOverrides(const CampaignSpec& spec) {
  std::vector<std::string> out;
  if (!spec.robot_override.empty()) out.push_back(spec.robot_override);
  out.insert(out.end(), spec.set.begin(), spec.set.end());
  return out;
}

CampaignTuning& tuningHooks() {
  static CampaignTuning hooks;
  return hooks;
}

const CampaignTuning& tuningPart() {
  const CampaignTuning& t = tuningHooks();
  if (!t.parameters || !t.run || !t.inputs)
    throw InvalidParameter(
        "command: tune needs the tuning component (cdcr::tuning), which this program does not have: run it with cdcr campaign "
        "(or call cdcr::io::enableTuningCampaigns() first)");
  return t;
}

/// `overrides` with what every point of the command gets last: a tuning point runs on one
/// thread (its result does not depend on it; the campaign's pool runs the points in parallel).
std::vector<std::string> withPointSettings(const CampaignSpec& spec, std::vector<std::string> overrides) {
  if (spec.command == CampaignCommand::Tune) overrides.emplace_back("threads=1");
  return overrides;
}

/// What a point's base decides of the table: its modules, whether it is a closed loop, and
/// its cells (compare) or tuned parameters (tune).
struct PointShape {
  int modules = 0;
  bool closed_loop = false;
  std::vector<std::string> labels;
};

/// The base with `overrides` (withPointSettings applied), loaded as its command's file.
PointShape loadPointBase(const CampaignSpec& spec, const std::vector<std::string>& overrides) {
  PointShape out;
  switch (spec.command) {
    case CampaignCommand::Simulate: {
      const ScenarioFile f = loadScenario(spec.base, overrides);
      out.modules = f.plant.robot.nq();
      out.closed_loop = f.closed_loop.has_value();
      break;
    }
    case CampaignCommand::Compare: {
      const ComparisonStudy study = loadComparisonFile(spec.base, overrides);
      for (const ComparisonCase& c : study.cases) out.labels.push_back(c.controller + "/" + c.scenario.plant.name);
      break;
    }
    case CampaignCommand::Track: out.modules = loadTrackFile(spec.base, overrides).scenario.plant.robot.nq(); break;
    case CampaignCommand::Tune: out.labels = tuningPart().parameters(spec.base, overrides); break;
  }
  return out;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.17g}", v) : std::string(); }

void parseKeepAndSet(const Ctx& ctx, const YAML::Node& root, CampaignSpec& spec) {
  if (const YAML::Node k = root["keep"]) {
    const std::string keep = text(ctx, k, "keep");
    if (keep == "summary")
      spec.keep = CampaignKeep::Summary;
    else if (keep == "all")
      spec.keep = CampaignKeep::All;
    else if (keep == "none")
      spec.keep = CampaignKeep::None;
    else
      ctx.fail(k, "keep", fmt::format("expected summary, all or none, got '{}'", keep));
  }
  if (const YAML::Node s = root["set"]) {
    if (!s.IsSequence()) ctx.fail(s, "set", fmt::format("expected a list of key.path=value, got {}", describe(s)));
    for (std::size_t i = 0; i < s.size(); ++i) {
      const std::string a = text(ctx, s[i], fmt::format("set[{}]", i));
      const auto eq = a.find('=');
      if (eq == std::string::npos || eq == 0)
        ctx.fail(s[i], fmt::format("set[{}]", i), fmt::format("expected key.path=value, got '{}'", a));
      checkKeyPath(ctx, s[i], fmt::format("set[{}]", i), a.substr(0, eq));  // the value is YAML, checked when applied
      spec.set.push_back(a);
    }
  }
}

/// grid, random or latin_hypercube: the design, n, seed and the keys; returns every key's
/// (key node, value node) and sets `section` to the mapping that holds them.
std::vector<std::pair<YAML::Node, YAML::Node>> parseDesign(const Ctx& ctx, const YAML::Node& root, CampaignSpec& spec,
                                                           std::string& section) {
  const int designs = (root["grid"] ? 1 : 0) + (root["random"] ? 1 : 0) + (root["latin_hypercube"] ? 1 : 0);
  if (designs != 1) ctx.fail(root, designs ? "grid" : "(top level)", "give exactly one of grid, random or latin_hypercube");

  std::vector<std::pair<YAML::Node, YAML::Node>> entries;  // (key node, value node)
  if (const YAML::Node g = root["grid"]) {
    spec.design = CampaignDesign::Grid;
    section = "grid";
    if (!g.IsMap() || g.size() == 0)
      ctx.fail(g, "grid", fmt::format("expected a mapping of key paths to lists of values, got {}", describe(g)));
    for (const auto& kv : g) entries.emplace_back(kv.first, kv.second);
  } else {
    const bool lhs = static_cast<bool>(root["latin_hypercube"]);
    section = lhs ? "latin_hypercube" : "random";
    spec.design = lhs ? CampaignDesign::LatinHypercube : CampaignDesign::Random;
    const YAML::Node r = root[section];
    rejectUnknownKeys(ctx, r, section, {"n", "seed", "vary"});
    if (!r["n"]) ctx.fail(r, section + ".n", "missing (the number of points, >= 1)");
    spec.n = integer(ctx, r["n"], section + ".n");
    if (spec.n <= 0 || spec.n > kMaxPoints) ctx.fail(r["n"], section + ".n", fmt::format("must be in [1, {}], got {}", kMaxPoints, spec.n));
    if (r["seed"]) {
      const long s = integer(ctx, r["seed"], section + ".seed");
      if (s < 0) ctx.fail(r["seed"], section + ".seed", fmt::format("must be >= 0, got {}", s));
      spec.seed = static_cast<std::uint64_t>(s);
    }
    const YAML::Node v = r["vary"];
    if (!v) ctx.fail(r, section + ".vary", "missing (a mapping of key paths to distributions)");
    if (!v.IsMap() || v.size() == 0)
      ctx.fail(v, section + ".vary", fmt::format("expected a mapping of key paths to distributions, got {}", describe(v)));
    section += ".vary";
    for (const auto& kv : v) entries.emplace_back(kv.first, kv.second);
  }
  std::set<std::string> seen;
  for (const auto& [k, v] : entries) {
    if (!k.IsScalar()) ctx.fail(k, section, "keys must be key paths");
    CampaignKey key;
    key.path = k.Scalar();
    checkKeyPath(ctx, k, section, key.path);
    const std::string where = join(section, key.path);
    if (!seen.insert(key.path).second) ctx.fail(k, where, "given twice");
    if (spec.design == CampaignDesign::Grid) {
      if (!v.IsSequence() || v.size() == 0) ctx.fail(v, where, fmt::format("expected a non-empty list of values, got {}", describe(v)));
      for (std::size_t i = 0; i < v.size(); ++i) key.values.push_back(valueText(v[i]));
    } else {
      key.dist = parseDistribution(ctx, v, where);
    }
    spec.keys.push_back(key);
  }
  return entries;
}

}  // namespace campaign_impl
using namespace campaign_impl;

CampaignSpec parseCampaignYaml(const std::string& text_in, const std::string& source, const std::string& base_dir) {
  const YAML::Node root = loadDocument(text_in, source, "campaign file");
  const Ctx ctx{source};
  rejectUnknownKeys(ctx, root, "", kCampaignKeys);
  CampaignSpec spec;
  spec.source = source;
  if (const YAML::Node c = root["command"]) {
    const std::string command = text(ctx, c, "command");
    if (command == "simulate")
      spec.command = CampaignCommand::Simulate;
    else if (command == "compare")
      spec.command = CampaignCommand::Compare;
    else if (command == "track")
      spec.command = CampaignCommand::Track;
    else if (command == "tune")
      spec.command = CampaignCommand::Tune;
    else
      ctx.fail(c, "command", fmt::format("expected simulate, compare, track or tune, got {}", quotedName(command)));
    if (spec.command == CampaignCommand::Tune && !campaignTuningEnabled())
      ctx.fail(c, "command",
               "tune needs the tuning component (cdcr::tuning), which this program does not have: run it with cdcr campaign "
               "(or call cdcr::io::enableTuningCampaigns() first)");
  }
  const char* kind = baseKind(spec.command);
  if (!root["base"]) ctx.fail(root, "base", fmt::format("missing (the {} every point runs)", kind));
  spec.base = resolvePath(base_dir, text(ctx, root["base"], "base"));
  std::error_code same_ec;
  if (cfs::equivalent(spec.base, source, same_ec))
    ctx.fail(root["base"], "base", fmt::format("{} is this campaign file (the base is a {})", quotedName(spec.base), kind));
  parseKeepAndSet(ctx, root, spec);
  std::string section;  // grid, random.vary or latin_hypercube.vary
  const std::vector<std::pair<YAML::Node, YAML::Node>> entries = parseDesign(ctx, root, spec, section);
  bool robot_keys = false;
  for (const CampaignKey& k : spec.keys) robot_keys = robot_keys || underRobot(k.path);
  for (const std::string& s : spec.set) robot_keys = robot_keys || underRobot(s.substr(0, s.find('=')));
  if (robot_keys && (spec.command == CampaignCommand::Simulate || spec.command == CampaignCommand::Track)) {
    // A preset name or a robot file has no keys to set: the points get the robot written out.
    // (Comparison and tuning files hold no robot: such a key is not one of theirs.)
    try {
      const YAML::Node base_root = loadDocument(readTextFile(spec.base, kind), spec.base, kind);
      const YAML::Node rb = base_root["robot"];
      if (rb && (rb.IsScalar() || (rb.IsMap() && (rb["preset"] || rb["file"]))))
        spec.robot_override =
            "robot=" + robotToYaml(robotFromScenarioNode(rb, spec.base, cfs::path(spec.base).parent_path().string(), "robot"));
    } catch (const InvalidParameter& e) {
      ctx.fail(root["base"], "base", e.what());
    }
  }
  // The base must load as the command's file with the fixed overrides (its own errors are
  // its own, not a point's).
  try {
    spec.labels = loadPointBase(spec, withPointSettings(spec, fixedOverrides(spec))).labels;
  } catch (const InvalidParameter& e) {
    ctx.fail(root["base"], "base",
             fmt::format("{} does not load as a {} (command: {}): {}", quotedName(spec.base), kind, toString(spec.command), e.what()));
  }
  const YAML::Node tree = baseTree(spec);
  for (std::size_t i = 0; i < spec.keys.size(); ++i) {
    CampaignKey& key = spec.keys[i];
    const std::string where = join(section, key.path);
    if (key.dist.kind == CampaignDistribution::Kind::Relative && spec.design != CampaignDesign::Grid) {
      const YAML::Node at = nodeAt(tree, key.path);
      double bv = 0;
      if (!at || !numericScalar(at) || parseNumber(at.Scalar(), bv) != NumberStatus::Ok)
        ctx.fail(entries[i].second, where,
                 fmt::format("relative: the base file has no number at {} to vary about (give uniform: [a, b] instead)", key.path));
      if (bv == 0) ctx.fail(entries[i].second, where, fmt::format("relative: the base value at {} is 0, which it cannot vary", key.path));
      key.dist.base_value = bv;
    }
  }
  if (spec.design == CampaignDesign::LatinHypercube)
    for (std::size_t j = 0; j < spec.keys.size(); ++j) spec.strata.push_back(campaign_detail::strataPermutation(spec.seed, j, spec.n));
  if (spec.design == CampaignDesign::Grid) {
    long total = 1;
    for (const CampaignKey& k : spec.keys) {
      if (total > kMaxPoints / static_cast<long>(k.values.size()))
        ctx.fail(root["grid"], "grid", fmt::format("more than {} points", kMaxPoints));
      total *= static_cast<long>(k.values.size());
    }
  }
  return spec;
}

void setCampaignTuning(const CampaignTuning& tuning) { tuningHooks() = tuning; }
bool campaignTuningEnabled() {
  const CampaignTuning& t = tuningHooks();
  return t.parameters && t.run && t.inputs;
}

CampaignCommand campaignCommandOf(const std::string& path) {
  try {
    const YAML::Node root = YAML::Load(readTextFile(path, "campaign file"));
    const YAML::Node c = root.IsMap() ? root["command"] : YAML::Node();
    if (c && c.IsScalar()) {
      for (const CampaignCommand k : {CampaignCommand::Compare, CampaignCommand::Track, CampaignCommand::Tune})
        if (c.Scalar() == toString(k)) return k;
    }
  } catch (const std::exception&) {  // loadCampaignFile says what is wrong
  }
  return CampaignCommand::Simulate;
}

CampaignSpec loadCampaignFile(const std::string& path) {
  const std::string text = readTextFile(path, "campaign file");
  return locatedYamlErrors(path, [&] { return parseCampaignYaml(text, path, cfs::path(path).parent_path().string()); });
}

long campaignSize(const CampaignSpec& spec) {
  if (spec.design != CampaignDesign::Grid) return spec.n;
  long total = 1;
  for (const CampaignKey& k : spec.keys) total *= static_cast<long>(k.values.size());
  return total;
}

CampaignPoint campaignPoint(const CampaignSpec& spec, long index) {
  const long total = campaignSize(spec);
  if (index < 0 || index >= total) throw std::out_of_range(fmt::format("campaign point {} of {}", index, total));
  CampaignPoint p;
  p.index = index;
  p.values.resize(spec.keys.size());
  if (spec.design == CampaignDesign::Grid) {
    long rest = index;
    for (std::size_t j = spec.keys.size(); j-- > 0;) {  // the last key varies fastest
      const auto m = static_cast<long>(spec.keys[j].values.size());
      p.values[j] = spec.keys[j].values[static_cast<std::size_t>(rest % m)];
      rest /= m;
    }
    return p;
  }
  for (std::size_t j = 0; j < spec.keys.size(); ++j) {
    double u = uniform01(spec.seed, static_cast<std::uint64_t>(index), j);
    if (spec.design == CampaignDesign::LatinHypercube) {
      // Stratum perm[index] of n, at the point's own place inside it (McKay, Beckman and Conover 1979).
      u = (static_cast<double>(spec.strata[j][static_cast<std::size_t>(index)]) + u) / static_cast<double>(spec.n);
    }
    const CampaignDistribution& d = spec.keys[j].dist;
    double x = 0;
    switch (d.kind) {
      case CampaignDistribution::Kind::Uniform: x = d.a + (d.b - d.a) * u; break;
      case CampaignDistribution::Kind::Normal: x = d.a + d.b * normalQuantile(u); break;
      case CampaignDistribution::Kind::LogUniform: x = std::exp(std::log(d.a) + (std::log(d.b) - std::log(d.a)) * u); break;
      case CampaignDistribution::Kind::Relative: x = d.base_value + d.a * std::abs(d.base_value) * (2 * u - 1); break;
    }
    p.values[j] = fmt::format("{}", x);  // the shortest text that reads back as x
  }
  return p;
}

std::vector<std::string> campaignOverrides(const CampaignSpec& spec, const CampaignPoint& point) {
  std::vector<std::string> out = fixedOverrides(spec);
  for (std::size_t j = 0; j < spec.keys.size(); ++j) out.push_back(spec.keys[j].path + "=" + point.values[j]);
  return withPointSettings(spec, std::move(out));
}

ScenarioFile campaignScenario(const CampaignSpec& spec, const CampaignPoint& point) {
  return loadScenario(spec.base, campaignOverrides(spec, point));
}

namespace campaign_impl {
std::string pointLabel(const CampaignSpec& spec, const CampaignPoint& p) {
  std::string s;
  for (std::size_t j = 0; j < spec.keys.size(); ++j) s += fmt::format("{}{}={}", j ? ", " : "", spec.keys[j].path, p.values[j]);
  return s;
}
}  // namespace campaign_impl
using namespace campaign_impl;

CampaignShape checkCampaignPoints(const CampaignSpec& spec, int threads) {
  const long total = campaignSize(spec);
  const int n = std::max(1, static_cast<int>(std::min<long>(threads, total)));
  std::vector<CampaignShape> shapes(static_cast<std::size_t>(n));
  std::vector<long> bad(static_cast<std::size_t>(n), -1);  // per thread: its first point that does not load
  std::vector<std::string> why(static_cast<std::size_t>(n));
  auto check = [&](int t) {
    for (long i = t; i < total; i += n) {
      try {
        const PointShape f = loadPointBase(spec, campaignOverrides(spec, campaignPoint(spec, i)));
        if (f.labels != spec.labels)
          throw InvalidParameter(fmt::format("its {} ({}) are not the base's ({}): they name the columns of runs.csv",
                                             spec.command == CampaignCommand::Compare ? "cells controller/scenario" : "tuned parameters",
                                             fmt::join(f.labels, ", "), fmt::join(spec.labels, ", ")));
        shapes[t].modules = std::max(shapes[t].modules, f.modules);
        shapes[t].closed_loop = shapes[t].closed_loop || f.closed_loop;
      } catch (const InvalidParameter& e) {
        bad[t] = i;
        why[t] = e.what();
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(n));
  for (int t = 1; t < n; ++t) pool.emplace_back(check, t);
  check(0);
  for (std::thread& t : pool) t.join();
  CampaignShape shape;
  long first = -1;
  std::string message;
  for (int t = 0; t < n; ++t) {
    shape.modules = std::max(shape.modules, shapes[t].modules);
    shape.closed_loop = shape.closed_loop || shapes[t].closed_loop;
    if (bad[t] >= 0 && (first < 0 || bad[t] < first)) {
      first = bad[t];
      message = why[t];
    }
  }
  if (first >= 0)  // the lowest index that fails, whatever the threads
    throw InvalidParameter(
        printable(fmt::format("{}: point {} ({}): {}", spec.source, first, pointLabel(spec, campaignPoint(spec, first)), message)));
  return shape;
}

namespace campaign_impl {

const char* const kControlColumns[] = {
    "IAE", "ISE", "ITAE", "ITSE", "overshoot", "rise_time", "settling_time", "steady_state_error", "peak_tension", "control_effort"};

const char* const kTrackColumns[] = {"tip_rms_error", "tip_max_error", "tip_final_error"};

std::vector<std::string> headerColumns(const CampaignSpec& spec, const CampaignShape& shape) {
  std::vector<std::string> h = {"index"};
  for (const CampaignKey& k : spec.keys) h.push_back(k.path);
  h.insert(h.end(), {"status", "wall_time"});
  switch (spec.command) {
    case CampaignCommand::Simulate:
      h.insert(h.end(), {"end_time", "steps", "rhs_evaluations"});
      if (shape.closed_loop) h.insert(h.end(), std::begin(kControlColumns), std::end(kControlColumns));
      for (int k = 1; k <= shape.modules; ++k)
        for (const char* c : {"peak_angle", "peak_time", "dominant_frequency", "tip_max_displacement"})
          h.push_back(fmt::format("{}{}", c, k));
      h.emplace_back("energy_max_drift");
      break;
    case CampaignCommand::Compare:
      for (const std::string& cell : spec.labels) {
        h.push_back(cell + "/status");
        for (const char* c : kControlColumns) h.push_back(cell + "/" + c);
      }
      break;
    case CampaignCommand::Track:
      h.insert(h.end(), {"end_time", "steps", "rhs_evaluations"});
      h.insert(h.end(), std::begin(kTrackColumns), std::end(kTrackColumns));
      for (int k = 1; k <= shape.modules; ++k) h.push_back(fmt::format("joint_rms_error{}", k));
      for (int k = 1; k <= shape.modules; ++k) h.push_back(fmt::format("joint_max_error{}", k));
      h.insert(h.end(), {"peak_tension", "peak_required_tension", "min_tension", "saturated"});
      break;
    case CampaignCommand::Tune:
      h.insert(h.end(), {"best_cost", "start_cost", "evaluations", "generations", "stopped_by"});
      h.insert(h.end(), spec.labels.begin(), spec.labels.end());
      break;
  }
  h.emplace_back("message");
  return h;
}

RunStatus runStatus(const IntegrationResult& ig) {
  return ig.status == IntegrationStatus::Ok            ? RunStatus::Ok
         : ig.status == IntegrationStatus::Interrupted ? RunStatus::Interrupted
                                                       : RunStatus::Diverged;
}

CampaignRunCells runSimulatePoint(const CampaignSpec& spec, const CampaignShape& shape, const std::vector<std::string>& overrides,
                                  const std::atomic<bool>* stop) {
  CampaignRunCells out;
  ScenarioFile f = loadScenario(spec.base, overrides);
  f.plant.integrator.stop = stop;
  Trajectory tr;
  Table series;
  RunSummary summary;
  std::string json;
  std::vector<double> control(std::size(kControlColumns), NAN);
  if (f.closed_loop) {
    f.closed_loop->plant.integrator.stop = stop;
    const ClosedLoopTrajectory cl = simulateClosedLoop(*f.closed_loop);
    f.closed_loop->plant.integrator.stop = nullptr;
    tr = cl.plant;
    series = closedLoopSeries(*f.closed_loop, cl);
    summary = summarize(*f.closed_loop, series);
    if (spec.keep != CampaignKeep::None) json = simulationSummaryJson(*f.closed_loop, cl, summary);
    const ControlMetrics m = controlMetrics(*f.closed_loop, cl);
    control = {m.iae,          m.ise,           m.itae, m.itse, m.overshoot, m.rise_time, m.settling_time, m.steady_state_error,
               m.peak_tension, m.control_effort};
  } else {
    tr = simulate(f.plant);
    f.plant.integrator.stop = nullptr;
    series = timeSeries(f.plant.robot, tr);
    summary = summarize(f.plant, series);
    if (spec.keep != CampaignKeep::None) json = simulationSummaryJson(f.plant, tr, summary);
  }
  const IntegrationResult& ig = tr.integration;
  out.status = runStatus(ig);
  out.message = ig.message;
  std::vector<std::string>& metrics = out.metrics;
  metrics.push_back(num(tr.t.empty() ? 0.0 : tr.t.back()));
  metrics.push_back(std::to_string(ig.stats.steps));
  metrics.push_back(std::to_string(ig.stats.rhs_evaluations));
  if (shape.closed_loop)
    for (const double v : control) metrics.push_back(f.closed_loop ? num(v) : std::string());
  for (int k = 0; k < shape.modules; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    const bool has = uk < summary.peak_angle.size();
    metrics.push_back(has ? num(summary.peak_angle[uk]) : "");
    metrics.push_back(has ? num(summary.peak_time[uk]) : "");
    metrics.push_back(has ? num(summary.dominant_frequency[uk]) : "");
    metrics.push_back(uk < summary.tip_max_displacement.size() ? num(summary.tip_max_displacement[uk]) : "");
  }
  metrics.push_back(num(summary.energy_max_drift));
  if (spec.keep != CampaignKeep::None) out.files.push_back({"summary.json", json});
  if (spec.keep == CampaignKeep::All) {
    out.files.push_back({"timeseries.csv", formatCsv(series)});
    out.files.push_back({"geometry.json", geometryJson(f.plant.robot)});
  }
  return out;
}

CampaignRunCells runComparePoint(const CampaignSpec& spec, const std::vector<std::string>& overrides, const std::atomic<bool>* stop) {
  CampaignRunCells out;
  const ComparisonStudy study = loadComparisonFile(spec.base, overrides);
  const std::vector<ComparisonRow> rows = runComparison(study, stop);
  if (rows.size() != study.cases.size()) {  // stopped before every run started
    out.status = RunStatus::Interrupted;
    return out;
  }
  std::vector<std::string> messages;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const ComparisonRow& r = rows[i];
    const ControlMetrics& m = r.metrics;
    out.metrics.emplace_back(toString(r.status));
    for (const double v :
         {m.iae, m.ise, m.itae, m.itse, m.overshoot, m.rise_time, m.settling_time, m.steady_state_error, m.peak_tension, m.control_effort})
      out.metrics.push_back(num(v));
    if (r.status == RunStatus::Interrupted) out.status = RunStatus::Interrupted;
    if (r.status != RunStatus::Ok && out.status == RunStatus::Ok) out.status = RunStatus::Diverged;
    if (r.status != RunStatus::Ok) messages.push_back(fmt::format("{}: {}", spec.labels[i], r.run.plant.integration.message));
  }
  out.message = fmt::format("{}", fmt::join(messages, "; "));
  if (spec.keep == CampaignKeep::Summary) out.files.push_back({"comparison.json", comparisonJson(study, rows)});
  if (spec.keep == CampaignKeep::All) out.files = comparisonFiles(study, rows);
  return out;
}

CampaignRunCells runTrackPoint(const CampaignSpec& spec, const CampaignShape& shape, const std::vector<std::string>& overrides,
                               const std::atomic<bool>* stop) {
  CampaignRunCells out;
  TrackFile f = loadTrackFile(spec.base, overrides);
  f.scenario.plant.integrator.stop = stop;
  const TrackingRun run = simulateTracking(f.scenario);
  f.scenario.plant.integrator.stop = nullptr;
  const TrackingScenario& ts = f.scenario;
  const Table series = trackingSeries(ts, run);
  const TrackingSummary s = summarizeTracking(ts, series);
  const Trajectory& tr = run.run.plant;
  const IntegrationResult& ig = tr.integration;
  out.status = runStatus(ig);
  out.message = ig.message;
  std::vector<std::string>& metrics = out.metrics;
  metrics.push_back(num(tr.t.empty() ? 0.0 : tr.t.back()));
  metrics.push_back(std::to_string(ig.stats.steps));
  metrics.push_back(std::to_string(ig.stats.rhs_evaluations));
  for (const double v : {s.tip_rms_error, s.tip_max_error, s.tip_final_error}) metrics.push_back(num(v));
  for (const std::vector<double>* per_module : {&s.joint_rms_error, &s.joint_max_error})
    for (int k = 0; k < shape.modules; ++k) {
      const auto uk = static_cast<std::size_t>(k);
      metrics.push_back(uk < per_module->size() ? num((*per_module)[uk]) : "");
    }
  for (const double v : {s.peak_tension, s.peak_required_tension, s.min_tension}) metrics.push_back(num(v));
  metrics.emplace_back(run.run.saturated ? "true" : "false");
  if (spec.keep != CampaignKeep::None) out.files.push_back({"summary.json", trackingSummaryJson(f, run, s)});
  if (spec.keep == CampaignKeep::All) {
    out.files.push_back({"timeseries.csv", formatCsv(series)});
    out.files.push_back({"geometry.json", geometryJson(ts.plant.robot)});
  }
  return out;
}

}  // namespace campaign_impl
using namespace campaign_impl;

CampaignPointResult runCampaignPoint(const CampaignSpec& spec, const CampaignShape& shape, long index, const std::atomic<bool>* stop) {
  const auto t0 = std::chrono::steady_clock::now();
  const CampaignPoint p = campaignPoint(spec, index);
  CampaignPointResult out;
  out.index = index;
  std::vector<std::string> cells = {std::to_string(p.index)};
  for (const std::string& v : p.values) cells.push_back(csvField(v));
  CampaignRunCells run;
  try {
    const std::vector<std::string> overrides = campaignOverrides(spec, p);
    switch (spec.command) {
      case CampaignCommand::Simulate: run = runSimulatePoint(spec, shape, overrides, stop); break;
      case CampaignCommand::Compare: run = runComparePoint(spec, overrides, stop); break;
      case CampaignCommand::Track: run = runTrackPoint(spec, shape, overrides, stop); break;
      case CampaignCommand::Tune: run = tuningPart().run(spec.base, overrides, spec.keep, stop); break;
    }
    const std::size_t want = headerColumns(spec, shape).size() - cells.size() - 3;  // status, wall_time, message
    if (run.status == RunStatus::Interrupted) run.metrics.resize(want);
    if (run.metrics.size() != want)
      throw std::logic_error(fmt::format("campaign point {}: {} metric cells for {} columns", index, run.metrics.size(), want));
  } catch (const std::exception& e) {  // e.g. fractional orders the operators reject: the point failed, the campaign goes on
    run = CampaignRunCells{};
    run.status = RunStatus::Failed;
    run.message = e.what();
    run.metrics.assign(headerColumns(spec, shape).size() - cells.size() - 3, "");
  }
  out.status = run.status;
  out.files = std::move(run.files);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  cells.push_back(toString(out.status));
  cells.push_back(fmt::format("{:.6g}", wall));
  for (const std::string& m : run.metrics) cells.push_back(csvField(m));
  cells.push_back(csvField(run.message));
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) out.row += ',';
    out.row += cells[i];
  }
  return out;
}

std::vector<CampaignPointResult> runCampaignPoints(const CampaignSpec& spec, const CampaignShape& shape, const std::vector<long>& indices,
                                                   const std::atomic<bool>* stop) {
  std::vector<CampaignPointResult> out;
  out.reserve(indices.size());
  for (const long i : indices) out.push_back(runCampaignPoint(spec, shape, i, stop));
  return out;
}

namespace campaign_impl {

/// Splits a CSV line into fields (RFC 4180 quotes).
std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

void writeAll(int fd, const std::string& data, const std::string& path) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t w = ::write(fd, data.data() + done, data.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(fmt::format("{}: cannot write: {}", path, std::strerror(errno)));
    }
    done += static_cast<std::size_t>(w);
  }
  if (::fdatasync(fd) != 0) throw std::runtime_error(fmt::format("{}: cannot sync: {}", path, std::strerror(errno)));
}

struct AppendFile {
  int fd = -1;
  ~AppendFile() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace campaign_impl
using namespace campaign_impl;

std::string campaignHeader(const CampaignSpec& spec, const CampaignShape& shape) {
  std::string h;
  const std::vector<std::string> cols = headerColumns(spec, shape);
  for (std::size_t i = 0; i < cols.size(); ++i) {
    if (i) h += ',';
    h += csvField(cols[i]);
  }
  return h + "\n";
}

namespace campaign_impl {

/// Reads an existing runs.csv at `csv`: the header must be `header`, every complete row one
/// of this campaign's points with its values, no point twice; marks them in `done`. Returns the
/// size of the complete lines (a trailing line without its newline, cut by a kill, is not read);
/// `sorted` tells whether the rows are in index order. Streams: the table is never held whole.
std::size_t readTable(const CampaignSpec& spec, const std::string& header, const std::string& csv, std::vector<char>& done, bool& sorted) {
  const long total = campaignSize(spec);
  std::ifstream in(csv, std::ios::binary);
  if (!in) throw InvalidParameter(fmt::format("--resume: {}: cannot open", csv));
  std::string row;
  std::size_t keep = 0;
  long last = -1, line = 0;
  while (std::getline(in, row)) {
    if (in.eof()) break;  // no newline: the partial last line
    ++line;
    keep += row.size() + 1;
    if (line == 1) {
      if (row + "\n" != header)
        throw InvalidParameter(fmt::format("--resume: {}: its header is not this campaign's (another campaign file wrote it)", csv));
      continue;
    }
    const std::vector<std::string> cells = splitCsv(row);
    long idx = -1;
    if (cells.size() < 1 + spec.keys.size() || parseWholeNumber(cells[0], idx) != NumberStatus::Ok || idx < 0 || idx >= total)
      throw InvalidParameter(fmt::format("--resume: {}:{}: not a row of this campaign", csv, line));
    const CampaignPoint p = campaignPoint(spec, idx);
    for (std::size_t j = 0; j < spec.keys.size(); ++j)
      if (cells[1 + j] != p.values[j])
        throw InvalidParameter(fmt::format("--resume: {}:{}: point {} has {}={}, this campaign gives it {}", csv, line, idx,
                                           spec.keys[j].path, cells[1 + j], p.values[j]));
    if (done[static_cast<std::size_t>(idx)]) throw InvalidParameter(fmt::format("--resume: {}:{}: point {} appears twice", csv, line, idx));
    done[static_cast<std::size_t>(idx)] = 1;
    sorted = sorted && idx > last;
    last = idx;
  }
  if (line == 0) throw InvalidParameter(fmt::format("--resume: {}: no header (another campaign file wrote it)", csv));
  return keep;
}

/// Rewrites runs.csv with its rows in index order (one rename).
void sortTable(const std::string& csv) {
  std::ifstream in(csv, std::ios::binary);
  std::string header, row;
  std::getline(in, header);
  std::vector<std::pair<long, std::string>> rows;
  while (std::getline(in, row)) rows.emplace_back(std::stol(row.substr(0, row.find(','))), row);
  std::sort(rows.begin(), rows.end());
  std::string text = header + "\n";
  for (const auto& r : rows) text += r.second + "\n";
  writeFilesAtomically({{csv, text}});
}

}  // namespace campaign_impl

struct CampaignTable::State {
  const CampaignSpec* spec = nullptr;
  CampaignShape shape;
  std::string header;
  cfs::path dir, csv;
  std::vector<long> todo;
  std::vector<char> claimed;  ///< per position in todo: its result is being added or written
  CampaignResult result;
  bool sorted = true;
  AppendFile out;
  std::mutex mu;
  std::map<std::size_t, CampaignPointResult> pending;  ///< position in todo -> finished, not yet written
  std::size_t next_write = 0;
  std::chrono::steady_clock::time_point start;
  std::function<void(const CampaignProgress&)> progress;

  /// Checks a result (its point is to do, its row is the point's), claims its point and writes
  /// its files; false when its point was claimed before.
  bool accept(const CampaignPointResult& r);
  /// Writes the rows that are next in todo order (under mu): each with its own write, or, with
  /// `one_write`, all of them in one write, synced once.
  void flush(bool one_write);
  std::size_t position(long index) const;  ///< of a point of todo
};

CampaignTable::CampaignTable(const CampaignSpec& spec, const std::string& out_dir, bool resume, int threads)
    : state_(std::make_unique<State>()) {
  if (threads < 1) throw std::invalid_argument(fmt::format("CampaignTable: threads must be >= 1, got {}", threads));
  State& s = *state_;
  s.spec = &spec;
  OutputDir::check("--out", out_dir);
  s.shape = checkCampaignPoints(spec, threads);
  s.header = campaignHeader(spec, s.shape);
  s.dir = cfs::path(out_dir);
  s.csv = s.dir / "runs.csv";
  s.result.total = campaignSize(spec);
  std::vector<char> done(static_cast<std::size_t>(s.result.total), 0);  // the points with a row
  std::error_code ec;
  if (!resume) {
    if (cfs::exists(s.dir, ec) && !cfs::is_empty(s.dir, ec))
      throw InvalidParameter(fmt::format("--out {}: the folder is not empty{} (choose a new folder)", out_dir,
                                         cfs::exists(s.csv, ec) ? "; it holds a campaign: --resume completes it" : ""));
    cfs::create_directories(s.dir, ec);
    if (ec) throw InvalidParameter(fmt::format("--out {}: cannot create the folder: {}", out_dir, ec.message()));
    writeFilesAtomically({{s.csv.string(), s.header}});
  } else {
    if (!cfs::exists(s.csv, ec))
      throw InvalidParameter(fmt::format("--resume: {} does not exist (run without --resume first)", s.csv.string()));
    const std::size_t keep = readTable(spec, s.header, s.csv.string(), done, s.sorted);
    // Checked: now the partial last line (a kill mid-write) goes, and the folder is no longer complete until this run ends.
    if (keep < cfs::file_size(s.csv, ec)) {
      cfs::resize_file(s.csv, keep, ec);
      if (ec) throw std::runtime_error(fmt::format("{}: cannot drop its partial last line: {}", s.csv.string(), ec.message()));
    }
    cfs::remove(s.dir / kRunMarker, ec);
  }
  long last_done = -1;
  for (long i = 0; i < s.result.total; ++i)
    if (!done[static_cast<std::size_t>(i)])
      s.todo.push_back(i);
    else
      last_done = i;
  s.claimed.assign(s.todo.size(), 0);
  s.result.done_before = s.result.total - static_cast<long>(s.todo.size());
  s.result.done = s.result.done_before;
  s.sorted = s.sorted && (s.todo.empty() || s.todo.front() > last_done);  // appended rows follow the kept ones
  s.out.fd = ::open(s.csv.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (s.out.fd < 0) throw std::runtime_error(fmt::format("{}: cannot open: {}", s.csv.string(), std::strerror(errno)));
  s.start = std::chrono::steady_clock::now();
}

CampaignTable::~CampaignTable() = default;

const CampaignShape& CampaignTable::shape() const { return state_->shape; }
const std::string& CampaignTable::header() const { return state_->header; }
const std::vector<long>& CampaignTable::todo() const { return state_->todo; }
long CampaignTable::total() const { return state_->result.total; }

void CampaignTable::setProgress(std::function<void(const CampaignProgress&)> progress) {
  const std::lock_guard<std::mutex> lock(state_->mu);
  state_->progress = std::move(progress);
}

bool CampaignTable::State::accept(const CampaignPointResult& r) {
  const auto it = std::lower_bound(todo.begin(), todo.end(), r.index);
  if (it == todo.end() || *it != r.index)
    throw std::invalid_argument(fmt::format("{}: point {} is not one this run has to do", csv.string(), r.index));
  const auto k = static_cast<std::size_t>(it - todo.begin());
  // The row must be this point's: its index and its values, as campaignPoint gives them.
  std::string prefix = std::to_string(r.index) + ",";
  for (const std::string& v : campaignPoint(*spec, r.index).values) prefix += csvField(v) + ",";
  if (r.row.compare(0, prefix.size(), prefix) != 0 || r.row.find_first_of("\r\n") != std::string::npos)
    throw std::invalid_argument(
        fmt::format("{}: the row given for point {} does not carry its index and values ({})", csv.string(), r.index, prefix));
  // Its files' names, checked before the point is claimed: names under the point's folder,
  // separated by '/' (a comparison's runs/<label>/<scenario>/), none empty or starting with '.'.
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto& [name, content] : r.files) {
    bool ok = !name.empty();
    for (std::size_t at = 0; ok; at = name.find('/', at) + 1) {
      ok = at < name.size() && name[at] != '.' && name[at] != '/';  // each part non-empty, not starting with '.'
      if (name.find('/', at) == std::string::npos) break;
    }
    if (!ok) throw std::invalid_argument(fmt::format("{}: point {}: '{}' is not a file name of its folder", csv.string(), r.index, name));
    files.push_back({(dir / "runs" / std::to_string(r.index) / name).string(), content});
  }
  {
    const std::lock_guard<std::mutex> lock(mu);
    if (claimed[k]) return false;  // a result of the same point came first
    claimed[k] = 1;
  }
  if (!files.empty()) writeFilesAtomically(files);  // before the row: a row's folder is complete
  return true;
}

void CampaignTable::State::flush(bool one_write) {
  std::string lines;
  while (!pending.empty() && pending.begin()->first == next_write) {
    const CampaignPointResult& w = pending.begin()->second;
    if (one_write)
      lines += w.row + "\n";
    else
      writeAll(out.fd, w.row + "\n", csv.string());  // one complete line, synced
    result.diverged += w.status == RunStatus::Diverged;
    result.failed += w.status == RunStatus::Failed;
    ++result.done;
    pending.erase(pending.begin());
    ++next_write;
    if (progress && !one_write)
      progress({result.done, result.total, static_cast<long>(next_write),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
  }
  if (one_write && !lines.empty()) {
    writeAll(out.fd, lines, csv.string());  // complete lines in one write, synced once
    if (progress)
      progress({result.done, result.total, static_cast<long>(next_write),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
  }
}

std::size_t CampaignTable::State::position(long index) const {
  return static_cast<std::size_t>(std::lower_bound(todo.begin(), todo.end(), index) - todo.begin());
}

bool CampaignTable::add(CampaignPointResult r) {
  State& s = *state_;
  if (!s.accept(r)) return false;
  const std::lock_guard<std::mutex> lock(s.mu);
  s.pending.emplace(s.position(r.index), std::move(r));
  s.flush(false);
  return true;
}

long CampaignTable::addAll(std::vector<CampaignPointResult> results) {
  State& s = *state_;
  std::vector<char> taken(results.size(), 0);
  for (std::size_t i = 0; i < results.size(); ++i) taken[i] = s.accept(results[i]) ? 1 : 0;
  const std::lock_guard<std::mutex> lock(s.mu);
  long added = 0;
  for (std::size_t i = 0; i < results.size(); ++i)
    if (taken[i]) {
      s.pending.emplace(s.position(results[i].index), std::move(results[i]));
      ++added;
    }
  s.flush(true);
  return added;
}

CampaignResult CampaignTable::finish() {
  State& s = *state_;
  const std::lock_guard<std::mutex> lock(s.mu);
  s.result.stopped = s.result.done < s.result.total;
  if (!s.result.stopped && !s.sorted) {
    sortTable(s.csv.string());  // rows resumed out of order
    s.sorted = true;
  }
  return s.result;
}

CampaignResult runCampaign(const CampaignSpec& spec, const CampaignOptions& options) {
  if (options.threads < 1) throw std::invalid_argument(fmt::format("runCampaign: threads must be >= 1, got {}", options.threads));
  CampaignTable table(spec, options.out, options.resume, options.threads);
  if (options.progress) table.setProgress(options.progress);
  const std::vector<long>& todo = table.todo();
  std::mutex mu;
  std::atomic<std::size_t> next_start{0};
  std::exception_ptr error;
  auto worker = [&] {
    while (true) {
      if (options.stop && options.stop->load()) return;
      {
        const std::lock_guard<std::mutex> lock(mu);
        if (error) return;
      }
      const std::size_t k = next_start.fetch_add(1);
      if (k >= todo.size()) return;
      try {
        CampaignPointResult r = runCampaignPoint(spec, table.shape(), todo[k], options.stop);
        if (r.status == RunStatus::Interrupted || (options.stop && options.stop->load())) return;  // not complete: --resume runs it
        table.add(std::move(r));
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        return;
      }
    }
  };
  const int nthreads =
      static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(options.threads), std::max<std::size_t>(todo.size(), 1)));
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(nthreads));
  for (int t = 0; t < nthreads; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return table.finish();
}

ResolvedInputs resolvedCampaignInputs(const std::string& path) {
  const CampaignSpec spec = loadCampaignFile(path);
  const std::vector<std::string> fixed = fixedOverrides(spec);
  // The keys the points set stay implicit where a default depends on them: the base's own
  // key paths (simulate, track), or the assignments the grid's values hold (a controller's
  // `set` of a comparison, the `set` of a tuning file).
  std::vector<std::string> later, assigned;
  for (const CampaignKey& k : spec.keys) {
    later.push_back(k.path);
    for (const std::string& v : k.values) {
      YAML::Node n;
      try {
        n = YAML::Load(v);
      } catch (const YAML::Exception&) {
        continue;  // not YAML: the point's check refuses it
      }
      std::vector<YAML::Node> items;
      if (n.IsSequence())
        for (const YAML::Node& e : n) items.push_back(e);
      else
        items.push_back(n);
      for (const YAML::Node& e : items)
        if (e.IsScalar() && e.Scalar().find('=') != std::string::npos) assigned.push_back(e.Scalar().substr(0, e.Scalar().find('=')));
    }
  }
  ResolvedInputs b;
  switch (spec.command) {
    case CampaignCommand::Simulate: {
      const ScenarioFile base = loadScenario(spec.base, fixed);
      b = resolvedScenarioInputs("simulate", spec.base, fixed, base.plant, {}, base.closed_loop ? &base.closed_loop->controller : nullptr,
                                 later);
      break;
    }
    case CampaignCommand::Compare: b = resolvedComparisonInputs(spec.base, fixed, assigned); break;
    case CampaignCommand::Track: b = resolvedTrackInputs(spec.base, fixed, loadTrackFile(spec.base, fixed), {}, later); break;
    case CampaignCommand::Tune: b = tuningPart().inputs(spec.base, fixed, assigned); break;
  }
  ResolvedInputs out;
  YAML::Node root = loadDocument(readTextFile(path, "campaign file"), path, "campaign file");
  root["base"] = fmt::format("base/{}.yaml", baseStem(spec.command));
  YAML::Emitter e;
  e << root;
  out.files.push_back({"campaign.yaml", std::string("# As run by cdcr campaign: the base resolved under base/.\n") + e.c_str() + "\n"});
  for (const auto& [name, content] : b.files) out.files.push_back({"base/" + name, content});
  out.rerun = {"campaign", "inputs/campaign.yaml"};
  return out;
}

void finishCampaignFolder(const std::string& dir, bool complete) {
  std::vector<std::pair<std::string, std::string>> files = provenanceFiles();
  for (auto& f : files) f.first = (cfs::path(dir) / f.first).string();
  if (!files.empty()) writeFilesAtomically(files);
  if (!complete) return;
  // The marker of a complete run folder (output_dir.hpp): every file now in DIR, so that
  // `cdcr rerun DIR` compares them all.
  std::vector<std::string> listing;
  for (const auto& e : cfs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) {
      const std::string rel = cfs::relative(e.path(), dir).generic_string();
      if (rel != kRunMarker && rel[0] != '.' && rel.find("/.") == std::string::npos) listing.push_back(rel);
    }
  std::sort(listing.begin(), listing.end());
  std::string text = "# A complete run of cdcr: these files were written together.\n";
  for (const std::string& rel : listing) text += rel + "\n";
  writeFilesAtomically({{(cfs::path(dir) / kRunMarker).string(), text}});
}

}  // namespace cdcr::io
