#include "cdcr/io/tuning_yaml.hpp"

#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cdcr/io/campaign.hpp"
#include "cdcr/io/output_dir.hpp"
#include "cdcr/io/provenance.hpp"
#include "cdcr/io/scenario_yaml.hpp"
#include "cdcr/io/status.hpp"
#include "summary_json.hpp"
#include "yaml_util.hpp"

namespace cdcr::io {
namespace {
using namespace detail;
namespace fs = std::filesystem;

std::string g17(double v) { return fmt::format("{:.17g}", v); }

nlohmann::ordered_json outcomeJson(const tuning::CandidateOutcome& o, const std::vector<tuning::TuningScenario>& sc) {
  nlohmann::ordered_json arr = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < o.scenarios.size(); ++i) {
    const tuning::ScenarioOutcome& s = o.scenarios[i];
    nlohmann::ordered_json j = {{"scenario", s.name}, {"weight", sc[i].weight}, {"status", toString(s.status)}, {"cost", s.cost}};
    if (!s.message.empty()) j["message"] = s.message;
    if (s.status == RunStatus::Ok) putMetrics(j["metrics"], s.metrics);
    arr.push_back(j);
  }
  return arr;
}

// Whole numbers narrowed to int/unsigned: range-checked first.
long bounded(const Ctx& ctx, const YAML::Node& n, const std::string& p, long lo, long hi) {
  const long v = integer(ctx, n, p);
  if (v < lo || v > hi) ctx.fail(n, p, fmt::format("must be in [{}, {}], got {}", lo, hi, v));
  return v;
}

unsigned unsignedOf(const Ctx& ctx, const YAML::Node& n, const std::string& p) {
  return static_cast<unsigned>(bounded(ctx, n, p, 0, 1000000));
}

// `scenarios`: closed-loop scenario files (or {file, weight}), each loaded with `set`.
void parseScenarios(const Ctx& ctx, const YAML::Node& root, const std::string& base, TuningFile& f) {
  const YAML::Node sc = root["scenarios"];
  if (!sc || !sc.IsSequence() || sc.size() == 0)
    ctx.fail(sc ? sc : root, "scenarios", "expected a non-empty list of closed-loop scenario files");
  for (std::size_t i = 0; i < sc.size(); ++i) {
    const std::string p = fmt::format("scenarios[{}]", i);
    std::string file;
    double weight = 1.0;
    if (sc[i].IsMap()) {
      rejectUnknownKeys(ctx, sc[i], p, {"file", "weight"});
      if (!sc[i]["file"]) ctx.fail(sc[i], p + ".file", "missing");
      file = text(ctx, sc[i]["file"], p + ".file");
      if (sc[i]["weight"]) weight = number(ctx, sc[i]["weight"], p + ".weight");
      if (!(weight > 0)) ctx.fail(sc[i]["weight"], p + ".weight", fmt::format("must be > 0, got {}", weight));
    } else {
      file = text(ctx, sc[i], p);
    }
    file = resolvePath(base, file);
    ScenarioFile loaded;
    std::string scenario_text;  // read once: tuned/<name>.yaml is written from this text
    try {
      scenario_text = readTextFile(file, "scenario file");
      loaded =
          locatedYamlErrors(file, [&] { return parseScenarioFileYaml(scenario_text, file, fs::path(file).parent_path().string(), f.set); });
    } catch (const InvalidParameter& e) {
      ctx.fail(sc[i], p, e.what());
    }
    if (!loaded.closed_loop) ctx.fail(sc[i], p, fmt::format("{} is not a closed-loop scenario (no controller block)", file));
    const std::string sname = loaded.closed_loop->plant.name;
    try {
      checkPathName(p + ": scenario name", sname);  // it names tuned/<name>.yaml
    } catch (const InvalidParameter& e) {
      ctx.failAt(sc[i], e.what());
    }
    f.scenario_files.push_back(file);
    f.scenario_texts.push_back(scenario_text);
    f.spec.scenarios.push_back({sname, *loaded.closed_loop, weight});
  }
}

// `parameters`: name: [min, max] or name: {min, max, scale}.
std::vector<tuning::FreeParameter> parseParameters(const Ctx& ctx, const YAML::Node& root) {
  const YAML::Node ps = root["parameters"];
  if (!ps || !ps.IsMap() || ps.size() == 0) ctx.fail(ps ? ps : root, "parameters", "expected a mapping of name: [min, max]");
  std::vector<tuning::FreeParameter> out;
  for (const auto& kv : ps) {
    const std::string name = kv.first.Scalar(), p = "parameters." + name;
    tuning::FreeParameter fp;
    fp.name = name;
    const YAML::Node v = kv.second;
    if (v.IsSequence()) {
      const std::vector<double> b = numbers(ctx, v, p);
      if (b.size() != 2) ctx.fail(v, p, fmt::format("expected [min, max], got {} numbers", b.size()));
      fp.lower = b[0], fp.upper = b[1];
    } else {
      rejectUnknownKeys(ctx, v, p, {"min", "max", "scale"});
      if (!v["min"] || !v["max"]) ctx.fail(v, p, "expected min and max");
      fp.lower = number(ctx, v["min"], p + ".min");
      fp.upper = number(ctx, v["max"], p + ".max");
      if (v["scale"]) {
        const std::string s = text(ctx, v["scale"], p + ".scale");
        if (s != "linear" && s != "log") ctx.fail(v["scale"], p + ".scale", fmt::format("'{}' is not linear or log", s));
        fp.log_scale = s == "log";
      }
    }
    out.push_back(fp);
  }
  return out;
}

// `cost`: metric, penalties, diverged.
void parseCost(const Ctx& ctx, const YAML::Node& c, tuning::CostSpec& cost) {
  rejectUnknownKeys(ctx, c, "cost", {"metric", "penalties", "diverged"});
  if (c["metric"]) cost.metric = text(ctx, c["metric"], "cost.metric");
  if (c["diverged"]) cost.diverged = number(ctx, c["diverged"], "cost.diverged");
  if (const YAML::Node pen = c["penalties"]) {
    rejectUnknownKeys(ctx, pen, "cost.penalties", {"overshoot", "settling_time", "peak_tension", "control_effort"});
    if (pen["overshoot"]) cost.overshoot = number(ctx, pen["overshoot"], "cost.penalties.overshoot");
    if (pen["settling_time"]) cost.settling_time = number(ctx, pen["settling_time"], "cost.penalties.settling_time");
    if (pen["peak_tension"]) cost.peak_tension = number(ctx, pen["peak_tension"], "cost.penalties.peak_tension");
    if (pen["control_effort"]) cost.control_effort = number(ctx, pen["control_effort"], "cost.penalties.control_effort");
  }
}

// `<at>.pso` (at: "algorithm" or "island_algorithms[i]").
void parsePso(const Ctx& ctx, const YAML::Node& p, const std::string& at, tuning::PsoOptions& pso) {
  const std::string k = at + ".pso";
  rejectUnknownKeys(ctx, p, k, {"omega", "eta1", "eta2", "max_vel", "variant", "neighbourhood", "neighbourhood_size"});
  if (p["omega"]) pso.omega = number(ctx, p["omega"], k + ".omega");
  if (p["eta1"]) pso.eta1 = number(ctx, p["eta1"], k + ".eta1");
  if (p["eta2"]) pso.eta2 = number(ctx, p["eta2"], k + ".eta2");
  if (p["max_vel"]) pso.max_vel = number(ctx, p["max_vel"], k + ".max_vel");
  if (p["variant"]) pso.variant = unsignedOf(ctx, p["variant"], k + ".variant");
  if (const YAML::Node nb = p["neighbourhood"]) {
    const std::string s = text(ctx, nb, k + ".neighbourhood");
    const std::vector<std::string> names = {"gbest", "lbest", "von_neumann", "adaptive_random"};
    const auto it = std::find(names.begin(), names.end(), s);
    if (it == names.end()) ctx.fail(nb, k + ".neighbourhood", fmt::format("'{}' is not one of {}", s, fmt::join(names, ", ")));
    pso.neighbourhood = static_cast<unsigned>(it - names.begin()) + 1;
  }
  if (p["neighbourhood_size"]) pso.neighbourhood_size = unsignedOf(ctx, p["neighbourhood_size"], k + ".neighbourhood_size");
}

// `algorithm` (or an entry of `island_algorithms`, at "island_algorithms[i]", read over a
// copy of `algorithm`): name, population and each algorithm's settings.
void parseAlgorithm(const Ctx& ctx, const YAML::Node& a, const std::string& at, tuning::AlgorithmSpec& al) {
  rejectUnknownKeys(ctx, a, at, {"name", "population", "pso", "cmaes", "de", "nsga2"});
  if (a["name"]) {
    const std::string name = text(ctx, a["name"], at + ".name");
    try {
      al.kind = tuning::algorithmFromName(name);
    } catch (const InvalidParameter& e) {  // keyed "algorithm.name": this entry's key instead
      ctx.fail(a["name"], at + ".name", e.problem());
    }
  }
  if (a["population"]) al.population = static_cast<int>(bounded(ctx, a["population"], at + ".population", 1, 1000000));
  if (const YAML::Node p = a["pso"]) parsePso(ctx, p, at, al.pso);
  if (const YAML::Node p = a["cmaes"]) {
    rejectUnknownKeys(ctx, p, at + ".cmaes", {"sigma0"});
    if (p["sigma0"]) al.cmaes.sigma0 = number(ctx, p["sigma0"], at + ".cmaes.sigma0");
  }
  if (const YAML::Node p = a["de"]) {
    rejectUnknownKeys(ctx, p, at + ".de", {"F", "CR", "variant"});
    if (p["F"]) al.de.F = number(ctx, p["F"], at + ".de.F");
    if (p["CR"]) al.de.CR = number(ctx, p["CR"], at + ".de.CR");
    if (p["variant"]) al.de.variant = unsignedOf(ctx, p["variant"], at + ".de.variant");
  }
  if (const YAML::Node p = a["nsga2"]) {
    rejectUnknownKeys(ctx, p, at + ".nsga2", {"cr", "eta_c", "m", "eta_m"});
    if (p["cr"]) al.nsga2.cr = number(ctx, p["cr"], at + ".nsga2.cr");
    if (p["eta_c"]) al.nsga2.eta_c = number(ctx, p["eta_c"], at + ".nsga2.eta_c");
    if (p["m"]) al.nsga2.m = number(ctx, p["m"], at + ".nsga2.m");
    if (p["eta_m"]) al.nsga2.eta_m = number(ctx, p["eta_m"], at + ".nsga2.eta_m");
  }
}

// `island_algorithms`: a non-empty list, each entry read as `algorithm` over `defaults`.
std::vector<tuning::AlgorithmSpec> parseIslandAlgorithms(const Ctx& ctx, const YAML::Node& list, const tuning::AlgorithmSpec& defaults) {
  if (!list.IsSequence() || list.size() == 0)
    ctx.fail(list, "island_algorithms",
             fmt::format("expected a non-empty list of algorithms ({{name: de, population: 8}}, ...), got {}", describe(list)));
  std::vector<tuning::AlgorithmSpec> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    tuning::AlgorithmSpec al = defaults;
    parseAlgorithm(ctx, list[i], fmt::format("island_algorithms[{}]", i), al);
    out.push_back(al);
  }
  return out;
}

// `budget`: generations, evaluations, wall_time.
void parseBudget(const Ctx& ctx, const YAML::Node& b, tuning::Budget& budget) {
  rejectUnknownKeys(ctx, b, "budget", {"generations", "evaluations", "wall_time"});
  if (b["generations"]) budget.generations = static_cast<int>(bounded(ctx, b["generations"], "budget.generations", 1, 100000000));
  if (b["evaluations"]) budget.evaluations = bounded(ctx, b["evaluations"], "budget.evaluations", 0, 1000000000000L);
  if (b["wall_time"]) budget.wall_time = number(ctx, b["wall_time"], "budget.wall_time");
}

// TuningSpec::validate on the parsed spec: its errors carry the key; name the file, or the
// --set that gave the value.
void checkSpec(const Ctx& ctx, const std::string& path, const tuning::TuningSpec& spec) {
  try {
    tuning::TuningSpec checked = spec;
    if (checked.algorithm.kind == tuning::Algorithm::Nsga2 && checked.objectives.empty()) checked.objectives = {"cost", "control_effort"};
    checked.validate();
  } catch (const InvalidParameter& e) {
    const std::string& key = e.key();
    for (const std::string& o : ctx.overridden)
      if (!key.empty() && (key == o || key.rfind(o + ".", 0) == 0)) throw InvalidParameter(fmt::format("--set {}", e.what()));
    throw InvalidParameter(fmt::format("{}: {}", path, e.what()));
  }
}

// Every setting of `al` that the mapping `a` (`algorithm` or an entry of `island_algorithms`)
// does not give: those of the algorithms not chosen too (they are read, and a --set of the
// name on a rerun would use them).
void writeAlgorithmDefaults(YAML::Node& a, const tuning::AlgorithmSpec& al) {
  fillDefault(a, "name", tuning::algorithmName(al.kind));
  fillDefault(a, "population", std::to_string(al.population));
  YAML::Node pso = a["pso"];
  fillDefault(pso, "omega", shortestText(al.pso.omega));
  fillDefault(pso, "eta1", shortestText(al.pso.eta1));
  fillDefault(pso, "eta2", shortestText(al.pso.eta2));
  fillDefault(pso, "max_vel", shortestText(al.pso.max_vel));
  fillDefault(pso, "variant", std::to_string(al.pso.variant));
  static const char* const kNeighbourhoods[] = {"gbest", "lbest", "von_neumann", "adaptive_random"};  // 1..4, as the loader reads them
  if (al.pso.neighbourhood >= 1 && al.pso.neighbourhood <= 4) fillDefault(pso, "neighbourhood", kNeighbourhoods[al.pso.neighbourhood - 1]);
  fillDefault(pso, "neighbourhood_size", std::to_string(al.pso.neighbourhood_size));
  a["pso"] = pso;
  YAML::Node cmaes = a["cmaes"];
  fillDefault(cmaes, "sigma0", shortestText(al.cmaes.sigma0));
  a["cmaes"] = cmaes;
  YAML::Node de = a["de"];
  fillDefault(de, "F", shortestText(al.de.F));
  fillDefault(de, "CR", shortestText(al.de.CR));
  fillDefault(de, "variant", std::to_string(al.de.variant));
  a["de"] = de;
  YAML::Node ns = a["nsga2"];
  fillDefault(ns, "cr", shortestText(al.nsga2.cr));
  fillDefault(ns, "eta_c", shortestText(al.nsga2.eta_c));
  fillDefault(ns, "m", shortestText(al.nsga2.m));
  fillDefault(ns, "eta_m", shortestText(al.nsga2.eta_m));
  a["nsga2"] = ns;
}

// A tuning file's defaults: every scenario's weight, every parameter's scale, the cost, the
// objectives, every algorithm's settings (those of the algorithms not chosen too: they are
// read, and a --set of algorithm.name on a rerun would use them), the budget, seed, threads
// and set.
void writeDefaults(YAML::Node& root, const TuningFile& f) {
  const tuning::TuningSpec& spec = f.spec;
  YAML::Node sc = root["scenarios"];
  for (std::size_t k = 0; sc && sc.IsSequence() && k < sc.size() && k < spec.scenarios.size(); ++k) {
    if (!sc[k].IsMap()) {
      YAML::Node m(YAML::NodeType::Map);
      m["file"] = sc[k].Scalar();
      sc[k] = m;
    }
    YAML::Node entry = sc[k];
    fillDefault(entry, "weight", shortestText(spec.scenarios[k].weight));
  }
  YAML::Node ps = root["parameters"];
  std::vector<std::string> names;
  for (const auto& kv : ps) names.push_back(kv.first.Scalar());
  for (std::size_t i = 0; i < names.size() && i < spec.parameters.size(); ++i) {
    YAML::Node v = ps[names[i]];
    if (v.IsSequence() && v.size() == 2) {
      YAML::Node m(YAML::NodeType::Map);
      m.SetStyle(YAML::EmitterStyle::Flow);
      m["min"] = YAML::Clone(v[0]), m["max"] = YAML::Clone(v[1]);
      ps[names[i]] = m;
      v = ps[names[i]];
    }
    fillDefault(v, "scale", spec.parameters[i].log_scale ? "log" : "linear");
  }
  YAML::Node cost = root["cost"];
  fillDefault(cost, "metric", spec.cost.metric);
  fillDefault(cost, "diverged", shortestText(spec.cost.diverged));
  YAML::Node pen = cost["penalties"];
  fillDefault(pen, "overshoot", shortestText(spec.cost.overshoot));
  fillDefault(pen, "settling_time", shortestText(spec.cost.settling_time));
  fillDefault(pen, "peak_tension", shortestText(spec.cost.peak_tension));
  fillDefault(pen, "control_effort", shortestText(spec.cost.control_effort));
  cost["penalties"] = pen;
  root["cost"] = cost;
  fillDefault(root, "objectives", flowSequence(spec.objectives));
  YAML::Node a = root["algorithm"];
  writeAlgorithmDefaults(a, spec.algorithm);
  root["algorithm"] = a;
  // Each entry of island_algorithms whole: what it took from `algorithm` written in, so that
  // the entry no longer depends on it.
  if (YAML::Node ia = root["island_algorithms"]; ia && ia.IsSequence()) {
    ia.SetStyle(YAML::EmitterStyle::Block);
    for (std::size_t i = 0; i < ia.size() && i < spec.island_algorithms.size(); ++i) {
      YAML::Node entry = ia[i];
      entry.SetStyle(YAML::EmitterStyle::Block);
      writeAlgorithmDefaults(entry, spec.island_algorithms[i]);
    }
  }
  YAML::Node b = root["budget"];
  fillDefault(b, "generations", std::to_string(spec.budget.generations));
  fillDefault(b, "evaluations", std::to_string(spec.budget.evaluations));
  fillDefault(b, "wall_time", shortestText(spec.budget.wall_time));
  root["budget"] = b;
  fillDefault(root, "seed", std::to_string(spec.seed));
  fillDefault(root, "threads", std::to_string(spec.threads));
  fillDefault(root, "islands", std::to_string(spec.islands));
  fillDefault(root, "set", flowSequence(f.set));
}

}  // namespace

TuningFile loadTuningFile(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root = loadDocument(readTextFile(path, "tuning file"), path, "tuning file");
  Ctx ctx{path, {}};
  for (const std::string& o : overrides) {
    applyOverride(root, o);
    ctx.overridden.push_back(o.substr(0, o.find('=')));
  }
  const std::string base = fs::path(path).parent_path().string();
  return locatedYamlErrors(path, [&] {
    rejectUnknownKeys(ctx, root, "",
                      {"name", "description", "scenarios", "set", "parameters", "cost", "objectives", "algorithm", "budget", "seed",
                       "threads", "islands", "island_algorithms"});
    TuningFile f;
    f.source = path;
    tuning::TuningSpec& spec = f.spec;
    spec.name = root["name"] ? text(ctx, root["name"], "name") : fs::path(path).stem().string();
    if (const YAML::Node set = root["set"]) {
      if (!set.IsSequence()) ctx.fail(set, "set", "expected a list of key.path=value assignments");
      for (std::size_t j = 0; j < set.size(); ++j) f.set.push_back(text(ctx, set[j], fmt::format("set[{}]", j)));
    }
    parseScenarios(ctx, root, base, f);
    spec.parameters = parseParameters(ctx, root);
    if (const YAML::Node c = root["cost"]) parseCost(ctx, c, spec.cost);
    if (const YAML::Node o = root["objectives"]) {
      if (!o.IsSequence()) ctx.fail(o, "objectives", "expected a list of names");
      for (std::size_t i = 0; i < o.size(); ++i) spec.objectives.push_back(text(ctx, o[i], fmt::format("objectives[{}]", i)));
    }
    if (const YAML::Node a = root["algorithm"]) parseAlgorithm(ctx, a, "algorithm", spec.algorithm);
    if (const YAML::Node ia = root["island_algorithms"]) spec.island_algorithms = parseIslandAlgorithms(ctx, ia, spec.algorithm);
    if (const YAML::Node b = root["budget"]) parseBudget(ctx, b, spec.budget);
    if (root["seed"]) {
      const long s = integer(ctx, root["seed"], "seed");
      if (s < 0 || s > 4294967295L) ctx.fail(root["seed"], "seed", fmt::format("must be in [0, 2^32), got {}", s));
      spec.seed = static_cast<unsigned>(s);
    }
    if (root["threads"]) spec.threads = static_cast<int>(bounded(ctx, root["threads"], "threads", 0, 4096));
    if (root["islands"]) spec.islands = static_cast<int>(bounded(ctx, root["islands"], "islands", 1, 1024));
    checkSpec(ctx, path, spec);
    return f;
  });
}

void writeTuningDefaults(ResolvedInputs& inputs, const TuningFile& loaded) {
  for (auto& [name, text] : inputs.files)
    if (name == "tuning.yaml") {
      YAML::Node root = loadDocument(text, name, "tuning file");
      writeDefaults(root, loaded);
      YAML::Emitter em;
      em.SetDoublePrecision(17);
      em << root;
      text = std::string(
                 "# As run by cdcr tune: overrides applied, every default written out, every scenario resolved under "
                 "scenarios/.\n") +
             em.c_str() + "\n";
    }
}

std::string gainsOverride(const ControllerSpec& c) {
  std::vector<std::string> mods;
  for (const PidGains& g : c.modules)
    mods.push_back(
        fmt::format("{{kp: {}, ki: {}, kd: {}, lambda: {}, mu: {}}}", g17(g.kp), g17(g.ki), g17(g.kd), g17(g.lambda), g17(g.mu)));
  return fmt::format("controller.gains=[{}]", fmt::join(mods, ", "));
}

std::vector<std::pair<std::string, std::string>> tuningFiles(const TuningFile& file, const tuning::TuningResult& result, int threads) {
  const tuning::TuningSpec& spec = file.spec;
  std::vector<std::pair<std::string, std::string>> files;
  files.push_back({"best.json", tuningBestJson(file, result)});
  files.push_back({"run.json", tuningRunJson(file, result, threads)});
  files.push_back({"history.csv", tuningHistoryCsv(result)});
  if (spec.algorithm.kind == tuning::Algorithm::Nsga2) files.push_back({"pareto.csv", tuningParetoCsv(file, result)});
  const ControllerSpec tuned = tuning::withParameters(spec.scenarios[0].scenario.controller, spec.parameters, result.run.best_x);
  for (std::size_t i = 0; i < spec.scenarios.size(); ++i)
    files.push_back({fmt::format("tuned/{}.yaml", spec.scenarios[i].name), tunedScenarioYaml(file, i, tuned)});
  files.push_back({"tuned_compare.yaml", tunedComparisonYaml(file, tuned)});
  return files;
}

namespace {

std::string cell(double v) { return std::isfinite(v) ? fmt::format("{:.17g}", v) : std::string(); }

CampaignRunCells runTuningPoint(const std::string& base, const std::vector<std::string>& overrides, CampaignKeep keep,
                                const std::atomic<bool>* stop) {
  CampaignRunCells out;
  const TuningFile f = loadTuningFile(base, overrides);
  const tuning::TuningResult r = tuning::tune(f.spec, {}, stop);
  if (r.run.best_x.empty() || r.run.stopped_by == tuning::StopReason::Interrupted) {
    out.status = RunStatus::Interrupted;  // not a point to record
    return out;
  }
  std::vector<std::string> messages;
  for (const tuning::ScenarioOutcome& so : r.best.scenarios)
    if (so.status != RunStatus::Ok) {
      out.status = RunStatus::Diverged;
      messages.push_back(so.message.empty() ? fmt::format("{}: {}", so.name, toString(so.status))
                                            : fmt::format("{}: {}: {}", so.name, toString(so.status), so.message));
    }
  for (std::size_t i = 0; i < messages.size(); ++i) out.message += (i ? "; " : "") + messages[i];
  out.metrics = {cell(r.best.cost), cell(r.start.cost), std::to_string(r.run.evaluations), std::to_string(r.run.generations),
                 toString(r.run.stopped_by)};
  for (const double x : r.run.best_x) out.metrics.push_back(cell(x));
  if (keep == CampaignKeep::Summary) out.files.push_back({"best.json", tuningBestJson(f, r)});
  if (keep == CampaignKeep::All) out.files = tuningFiles(f, r, f.spec.threads > 0 ? f.spec.threads : 1);
  return out;
}

}  // namespace

void enableTuningCampaigns() {
  CampaignTuning t;
  t.parameters = [](const std::string& base, const std::vector<std::string>& overrides) {
    std::vector<std::string> names;
    for (const tuning::FreeParameter& p : loadTuningFile(base, overrides).spec.parameters) names.push_back(p.name);
    return names;
  };
  t.run = runTuningPoint;
  t.inputs = [](const std::string& base, const std::vector<std::string>& overrides, const std::vector<std::string>& later) {
    ResolvedInputs in = resolvedTuningInputs(base, overrides, later);
    writeTuningDefaults(in, loadTuningFile(base, overrides));
    return in;
  };
  setCampaignTuning(t);
}

std::string tuningBestJson(const TuningFile& file, const tuning::TuningResult& r) {
  nlohmann::ordered_json j;
  j["name"] = file.spec.name;
  // With island_algorithms: the best island's (every island's in `islands`).
  const bool own_algorithms = !file.spec.island_algorithms.empty() && !r.islands.empty();
  j["algorithm"] =
      tuning::algorithmName(own_algorithms ? r.islands[static_cast<std::size_t>(r.best_island)].algorithm : file.spec.algorithm.kind);
  j["seed"] = file.spec.seed;
  nlohmann::ordered_json params = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < r.parameter_names.size() && i < r.run.best_x.size(); ++i) params[r.parameter_names[i]] = r.run.best_x[i];
  j["params"] = params;
  j["cost"] = r.run.best_f.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(r.best.cost);
  if (!file.spec.objectives.empty() || file.spec.algorithm.kind == tuning::Algorithm::Nsga2) j["objectives"] = r.best.objectives;
  if (!r.run.best_x.empty()) {
    const ControllerSpec tuned = tuning::withParameters(file.spec.scenarios[0].scenario.controller, file.spec.parameters, r.run.best_x);
    j["gains"] = gainsJson(tuned);
  }
  j["scenarios"] = outcomeJson(r.best, file.spec.scenarios);
  j["generations"] = r.run.generations;
  j["evaluations"] = r.run.evaluations;
  j["stopped_by"] = toString(r.run.stopped_by);
  if (!r.front.empty()) j["pareto_front_size"] = r.front.size();
  if (file.spec.islands > 1) {
    nlohmann::ordered_json islands = nlohmann::ordered_json::array();
    for (const tuning::IslandOutcome& i : r.islands) {
      nlohmann::ordered_json one = {{"seed", i.seed}};
      if (own_algorithms) one["algorithm"] = tuning::algorithmName(i.algorithm);
      one["cost"] = std::isfinite(i.best_cost) ? nlohmann::ordered_json(i.best_cost) : nullptr;
      one["evaluations"] = i.evaluations;
      islands.push_back(one);
    }
    j["islands"] = islands;
    j["best_island"] = r.best_island;
  }
  return j.dump(2) + "\n";
}

std::string tuningRunJson(const TuningFile& file, const tuning::TuningResult& r, int threads) {
  nlohmann::ordered_json j;
  j["name"] = file.spec.name;
  j["threads"] = threads;
  j["wall_time"] = r.run.wall_time;
  j["evaluations"] = r.run.evaluations;
  j["evaluations_per_second"] = r.run.wall_time > 0 ? r.run.evaluations / r.run.wall_time : 0.0;
  j["simulations_per_second"] = r.run.wall_time > 0 ? r.run.evaluations * file.spec.scenarios.size() / r.run.wall_time : 0.0;
  j["generations"] = r.run.generations;
  j["stopped_by"] = toString(r.run.stopped_by);
  return j.dump(2) + "\n";
}

std::string tuningHistoryCsv(const tuning::TuningResult& r) {
  std::string out = "generation,evaluations,best_cost,mean_cost,wall_time_s\n";
  for (const tuning::GenerationRecord& g : r.run.history)
    out += fmt::format("{},{},{},{},{:.6g}\n", g.generation, g.evaluations, g17(g.best), g17(g.mean), g.wall_time);
  return out;
}

std::string tuningParetoCsv(const TuningFile& file, const tuning::TuningResult& r) {
  std::vector<std::string> head = file.spec.objectives.empty() ? std::vector<std::string>{"cost", "control_effort"} : file.spec.objectives;
  for (const std::string& p : r.parameter_names) head.push_back(p);
  std::string out = fmt::format("{}\n", fmt::join(head, ","));
  for (std::size_t i = 0; i < r.run.front_x.size(); ++i) {
    std::vector<std::string> cells;
    for (double v : r.run.front_f[i]) cells.push_back(g17(v));
    for (double v : r.run.front_x[i]) cells.push_back(g17(v));
    out += fmt::format("{}\n", fmt::join(cells, ","));
  }
  return out;
}

std::string tunedScenarioYaml(const TuningFile& file, std::size_t i, const ControllerSpec& tuned) {
  const std::string& src = file.scenario_files.at(i);
  YAML::Node root =
      loadDocument(i < file.scenario_texts.size() ? file.scenario_texts[i] : readTextFile(src, "scenario file"), src, "scenario file");
  for (const std::string& o : file.set) applyOverride(root, o);
  applyOverride(root, gainsOverride(tuned));
  const std::string base = fs::path(src).parent_path().string();
  if (root["robot"] && root["robot"].IsMap() && root["robot"]["file"])
    root["robot"]["file"] = fs::absolute(resolvePath(base, root["robot"]["file"].Scalar())).lexically_normal().string();
  root["name"] = file.spec.scenarios[i].name + "_tuned";
  YAML::Emitter em;
  em.SetDoublePrecision(17);
  em << root;
  return fmt::format("# {} with the gains tuned by {} ({}), written by cdcr tune.\n{}\n", src, file.source, file.spec.name, em.c_str());
}

std::string tunedComparisonYaml(const TuningFile& file, const ControllerSpec& tuned) {
  YAML::Node root;
  root["name"] = file.spec.name + "_compare";
  for (const std::string& f : file.scenario_files) root["scenarios"].push_back(fs::absolute(f).lexically_normal().string());
  YAML::Node start, best;
  const std::string name = file.spec.scenarios.front().scenario.controller.name;
  const std::string base = name.empty() ? "initial" : name;  // labels name folders: never empty
  start["label"] = base;
  best["label"] = base + "-tuned";
  start["set"] = YAML::Node(YAML::NodeType::Sequence);
  for (const std::string& o : file.set) start["set"].push_back(o), best["set"].push_back(o);
  best["set"].push_back(gainsOverride(tuned));
  root["controllers"].push_back(start);
  root["controllers"].push_back(best);
  YAML::Emitter em;
  em << root;
  return fmt::format(
      "# The starting controller of {} against the tuned one, written by cdcr tune.\n"
      "# cdcr compare THIS_FILE --out DIR\n{}\n",
      file.source, em.c_str());
}

}  // namespace cdcr::io
