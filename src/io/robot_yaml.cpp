#include "cdcr/io/robot_yaml.hpp"

#include "cdcr/model/limits.hpp"
#include "cdcr/model/presets.hpp"
#include "yaml_util.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>

namespace cdcr::io {
namespace {

using detail::Ctx;
using detail::describe;
using detail::number;
using detail::rejectUnknownKeys;

const std::vector<std::string> kTopKeys = {"name", "gravity", "model", "module_defaults", "modules", "uniform"};
const std::vector<std::string> kModuleKeys = {"length",
                                              "plane_angle",
                                              "plane_angle_deg",
                                              "mass",
                                              "inertia_x",
                                              "inertia_y",
                                              "inertia_z",
                                              "damping",
                                              "bending_stiffness",
                                              "youngs_modulus",
                                              "area_moment",
                                              "cable_distance",
                                              "sheets",
                                              "bending_stiffness_out",
                                              "torsional_stiffness",
                                              "backbone",
                                              "friction_coefficient",
                                              "routes"};
const std::vector<std::string> kBackboneKeys = {"width", "thickness", "youngs_modulus", "poisson_ratio", "shear_modulus"};
const std::vector<std::string> kSheetKeys = {"count", "mass", "inertia_x", "inertia_y", "inertia_z", "positions"};

// A module's keys: its own mapping first, then module_defaults.
struct ModuleView {
  const Ctx& ctx;
  YAML::Node own, defaults;
  std::string own_path;
  std::string defaults_path = "module_defaults";  ///< with the robot's own key path in front

  struct Found {
    YAML::Node node;
    std::string path;
  };
  // Alternative spellings of one quantity form a group: a module that gives any key of a
  // group takes none of that group from module_defaults. `backbone` (the strip's geometry)
  // is an alternative to each of the three stiffnesses it gives.
  static const std::vector<std::vector<std::string>>& groups() {
    static const std::vector<std::vector<std::string>> g = {{"plane_angle", "plane_angle_deg"},
                                                            {"bending_stiffness", "youngs_modulus", "area_moment", "backbone"},
                                                            {"bending_stiffness_out", "backbone"},
                                                            {"torsional_stiffness", "backbone"}};
    return g;
  }
  std::optional<Found> find(const std::string& key) const {
    if (own[key]) return Found{own[key], own_path + "." + key};
    for (const auto& g : groups())
      if (std::find(g.begin(), g.end(), key) != g.end())
        for (const std::string& other : g)
          if (own[other]) return std::nullopt;
    if (defaults && defaults[key]) return Found{defaults[key], defaults_path + "." + key};
    return std::nullopt;
  }
  std::optional<double> optional(const std::string& key) const {
    const auto f = find(key);
    if (!f) return std::nullopt;
    return number(ctx, f->node, f->path);
  }
  double required(const std::string& key, const char* unit) const {
    const auto v = optional(key);
    if (!v) ctx.fail(own, own_path + "." + key, fmt::format("missing (a number in {})", unit));
    return *v;
  }
};

// The three stiffnesses of a thin rectangular strip, `width` across its bending direction and
// `thickness` along it (docs/robot-file.md, "The backbone's geometry"): in the bending plane
// E w t^3 / 12, out of it E t w^3 / 12, in torsion G w t^3 (1 - 0.630 t / w) / 3 (Saint-Venant's
// thin rectangle), G = E / (2 (1 + nu)) unless given.
struct StripStiffness {
  double in_plane, out_of_plane, torsion;  // [N m^2]
};

StripStiffness parseBackbone(const Ctx& ctx, const YAML::Node& node, const std::string& path) {
  if (!node.IsMap())
    ctx.fail(node, path,
             fmt::format("expected a mapping (width, thickness, youngs_modulus, poisson_ratio or shear_modulus), got {}", describe(node)));
  rejectUnknownKeys(ctx, node, path, kBackboneKeys);
  const auto positive = [&](const char* key, const char* unit) {
    if (!node[key]) ctx.fail(node, path + "." + key, fmt::format("missing (a number in {})", unit));
    const double v = number(ctx, node[key], path + "." + key);
    if (!(v > 0)) ctx.fail(node[key], path + "." + key, fmt::format("must be > 0 {}, got {}", unit, v));
    return v;
  };
  const double w = positive("width", "m"), t = positive("thickness", "m"), E = positive("youngs_modulus", "Pa");
  if (t > w) ctx.fail(node["thickness"], path + ".thickness", fmt::format("must be <= width ({} m) for a strip, got {} m", w, t));
  if (node["poisson_ratio"] && node["shear_modulus"]) ctx.fail(node, path, "give poisson_ratio [-] or shear_modulus [Pa], not both");
  double G = 0.0;
  if (node["shear_modulus"]) {
    G = positive("shear_modulus", "Pa");
  } else {
    if (!node["poisson_ratio"]) ctx.fail(node, path + ".poisson_ratio", "missing (poisson_ratio [-] or shear_modulus [Pa])");
    const double nu = number(ctx, node["poisson_ratio"], path + ".poisson_ratio");
    if (!(nu > -1.0 && nu < 0.5)) ctx.fail(node["poisson_ratio"], path + ".poisson_ratio", fmt::format("must be in (-1, 0.5), got {}", nu));
    G = E / (2.0 * (1.0 + nu));
  }
  const double t3 = t * t * t;
  return {E * w * t3 / 12.0, E * t * w * w * w / 12.0, G * w * t3 * (1.0 - 0.630 * t / w) / 3.0};
}

Module parseModule(const ModuleView& view) {
  Module m;
  m.length = view.required("length", "m");
  const auto rad = view.optional("plane_angle"), deg = view.optional("plane_angle_deg");
  if (rad && deg) view.ctx.fail(view.own, view.own_path, "give plane_angle [rad] or plane_angle_deg [deg], not both");
  if (!rad && !deg) view.ctx.fail(view.own, view.own_path + ".plane_angle", "missing (plane_angle [rad] or plane_angle_deg [deg])");
  m.plane_angle = rad ? *rad : *deg * std::numbers::pi / 180.0;
  m.mass = view.required("mass", "kg");
  m.inertia.x() = view.required("inertia_x", "kg m^2");
  m.inertia.y() = view.required("inertia_y", "kg m^2");
  m.inertia.z() = view.optional("inertia_z").value_or(m.inertia.x() + m.inertia.y());  // thin-plate rule
  const auto ei = view.optional("bending_stiffness"), e = view.optional("youngs_modulus"), ib = view.optional("area_moment");
  if (ei && (e || ib))
    view.ctx.fail(view.own, view.own_path, "give bending_stiffness [N m^2] or youngs_modulus [Pa] with area_moment [m^4], not both");
  const auto backbone = view.find("backbone");
  std::optional<StripStiffness> strip;
  if (backbone) {
    for (const char* other : {"bending_stiffness", "youngs_modulus", "area_moment", "bending_stiffness_out", "torsional_stiffness"})
      if (const auto f = view.find(other))
        view.ctx.fail(f->node, f->path,
                      fmt::format("give backbone (the strip's geometry, which sets every stiffness) or {}, not both", other));
    strip = parseBackbone(view.ctx, backbone->node, backbone->path);
  }
  if (strip) {
    m.bending_stiffness = strip->in_plane;
  } else if (ei) {
    m.bending_stiffness = *ei;
  } else if (e && ib) {
    m.bending_stiffness = *e * *ib;
  } else {
    view.ctx.fail(view.own, view.own_path + ".bending_stiffness",
                  "missing (bending_stiffness [N m^2], or youngs_modulus [Pa] with area_moment [m^4])");
  }
  m.damping = view.optional("damping").value_or(0.0);
  m.cable_distance = view.required("cable_distance", "m");
  m.bending_stiffness_out = strip ? strip->out_of_plane : view.optional("bending_stiffness_out").value_or(0.0);
  m.torsional_stiffness = strip ? strip->torsion : view.optional("torsional_stiffness").value_or(0.0);
  m.friction_coefficient = view.optional("friction_coefficient").value_or(0.0);
  if (const YAML::Node rn = view.own["routes"]) {
    // cable name -> one [x, y] per sheet [m]; which cables may pass, and the counts, are the
    // robot's checks (Robot::validate)
    const Ctx& ctx = view.ctx;
    const std::string rp = view.own_path + ".routes";
    if (!rn.IsMap())
      ctx.fail(rn, rp, fmt::format("expected a mapping of cable names (1_1, 2_2, ...) to lists of holes [x, y] [m], got {}", describe(rn)));
    for (const auto& kv : rn) {
      const std::string name = detail::text(ctx, kv.first, rp);
      CableRoute route;
      route.cable = cableIndexOf(name);
      if (route.cable < 0) ctx.fail(kv.first, rp, fmt::format("expected a cable name <module>_<1|2>, got {}", quotedName(name)));
      const std::string hp = fmt::format("{}.{}", rp, name);
      const YAML::Node holes = kv.second;
      if (!holes.IsSequence())
        ctx.fail(holes, hp, fmt::format("expected a list of holes [x, y] [m], one per sheet, got {}", describe(holes)));
      for (std::size_t i = 0; i < holes.size(); ++i) {
        const std::string ip = fmt::format("{}[{}]", hp, i);
        if (!holes[i].IsSequence() || holes[i].size() != 2)
          ctx.fail(holes[i], ip, fmt::format("expected [x, y] [m], got {}", describe(holes[i])));
        route.holes.emplace_back(number(ctx, holes[i][0], ip + "[0]"), number(ctx, holes[i][1], ip + "[1]"));
      }
      for (const CableRoute& other : m.routes)
        if (other.cable == route.cable) ctx.fail(kv.first, hp, "given twice");
      m.routes.push_back(std::move(route));
    }
  }
  if (const auto sh = view.find("sheets")) {
    const Ctx& ctx = view.ctx;
    rejectUnknownKeys(ctx, sh->node, sh->path, kSheetKeys);
    auto req = [&](const char* key, const char* unit) {
      if (!sh->node[key]) ctx.fail(sh->node, sh->path + "." + key, fmt::format("missing (a number in {})", unit));
      return number(ctx, sh->node[key], sh->path + "." + key);
    };
    const long count = detail::integer(ctx, sh->node["count"] ? sh->node["count"] : YAML::Node(), sh->path + ".count");
    if (count < 0 || count > 100000) ctx.fail(sh->node["count"], sh->path + ".count", fmt::format("must be in 0..100000, got {}", count));
    m.sheets.count = static_cast<int>(count);
    m.sheets.mass = req("mass", "kg");
    m.sheets.inertia.x() = req("inertia_x", "kg m^2");
    m.sheets.inertia.y() = req("inertia_y", "kg m^2");
    m.sheets.inertia.z() =
        sh->node["inertia_z"] ? number(ctx, sh->node["inertia_z"], sh->path + ".inertia_z") : m.sheets.inertia.x() + m.sheets.inertia.y();
    if (sh->node["positions"]) m.sheets.positions = detail::numbers(ctx, sh->node["positions"], sh->path + ".positions");
    // No sheets: their mass and inertia describe nothing (and a robot written out has no
    // sheets block then), so the module holds the empty description.
    if (m.sheets.count == 0 && m.sheets.positions.empty()) m.sheets = SheetSpec{};
  }
  return m;
}

}  // namespace

ModelSpec modelFromYaml(const YAML::Node& node, const std::string& source, const std::string& path, ModelSpec spec) {
  const Ctx ctx{source};
  rejectUnknownKeys(ctx, node, path, {"type", "segments", "mass_distribution", "nodes"});
  if (node["type"]) {
    const std::string t = detail::text(ctx, node["type"], path + ".type");
    if (t == "cc")
      spec.type = ModelType::cc;
    else if (t == "pcc")
      spec.type = ModelType::pcc;
    else if (t == "cosserat")
      spec.type = ModelType::cosserat;
    else
      ctx.fail(node["type"], path + ".type", fmt::format("expected cc, pcc or cosserat, got '{}'", t));
  }
  if (node["nodes"]) {
    const long n = detail::integer(ctx, node["nodes"], path + ".nodes");
    if (n < 1 || n > 100000) ctx.fail(node["nodes"], path + ".nodes", fmt::format("must be in 1..100000, got {}", n));
    spec.nodes = static_cast<int>(n);
  }
  if (node["segments"]) {
    const long n = detail::integer(ctx, node["segments"], path + ".segments");
    if (n < 1 || n > 4096) ctx.fail(node["segments"], path + ".segments", fmt::format("must be in 1..4096, got {}", n));
    spec.segments = static_cast<int>(n);
  }
  if (node["mass_distribution"]) {
    const std::string t = detail::text(ctx, node["mass_distribution"], path + ".mass_distribution");
    if (t == "uniform")
      spec.mass_distribution = MassDistribution::uniform;
    else if (t == "sheets")
      spec.mass_distribution = MassDistribution::sheets;
    else if (t == "auto")
      spec.mass_distribution = MassDistribution::automatic;
    else
      ctx.fail(node["mass_distribution"], path + ".mass_distribution", fmt::format("expected uniform, sheets or auto, got '{}'", t));
  }
  return spec;
}

Robot robotFromYaml(const YAML::Node& node, const std::string& source, const std::string& key_path) {
  const Ctx ctx{source};
  const std::string prefix = key_path.empty() ? "" : key_path + ".";
  rejectUnknownKeys(ctx, node, key_path, kTopKeys);
  Robot robot;
  if (node["name"]) robot.name = detail::text(ctx, node["name"], prefix + "name");
  if (const YAML::Node g = node["gravity"]) {
    if (!g.IsSequence() || g.size() != 3)
      ctx.fail(g, prefix + "gravity", fmt::format("expected a list of 3 numbers [m/s^2], got {}", describe(g)));
    for (int i = 0; i < 3; ++i) robot.gravity[i] = number(ctx, g[i], fmt::format("{}gravity[{}]", prefix, i));
  }
  if (const YAML::Node mdl = node["model"]) robot.model = modelFromYaml(mdl, source, prefix + "model", robot.model);
  if (const YAML::Node u = node["uniform"]) {
    // n copies of the paper's module in the given bending planes (presets::uniform)
    if (node["modules"] || node["module_defaults"])
      ctx.fail(u, prefix + "uniform", "give uniform or modules (with module_defaults), not both");
    const std::string up = prefix + "uniform";
    rejectUnknownKeys(ctx, u, up, {"modules", "plane_angles", "plane_angles_deg"});
    if (!u["modules"]) ctx.fail(u, up + ".modules", "missing (the number of modules)");
    const long n = detail::integer(ctx, u["modules"], up + ".modules");
    if (n < 1 || n > limits::kModules)
      ctx.fail(u["modules"], up + ".modules", fmt::format("must be in 1..{}, got {}", limits::kModules, n));
    const bool rad = static_cast<bool>(u["plane_angles"]), deg = static_cast<bool>(u["plane_angles_deg"]);
    if (rad == deg) ctx.fail(u, up, "give plane_angles [rad] or plane_angles_deg [deg] (one per module)");
    const std::string ap = up + (rad ? ".plane_angles" : ".plane_angles_deg");
    std::vector<double> angles = detail::numbers(ctx, rad ? u["plane_angles"] : u["plane_angles_deg"], ap);
    if (static_cast<long>(angles.size()) != n)
      ctx.fail(rad ? u["plane_angles"] : u["plane_angles_deg"], ap,
               fmt::format("expected {} values (one per module), got {}", n, angles.size()));
    if (deg)
      for (double& a : angles) a *= std::numbers::pi / 180.0;
    const Robot shape = presets::uniform(static_cast<int>(n), angles);
    robot.modules = shape.modules;
    if (!node["name"]) robot.name = shape.name;
    try {
      robot.validate();
    } catch (const InvalidParameter& e) {
      throw InvalidParameter(fmt::format("{}: {}{}", source, prefix, e.what()));
    }
    return robot;
  }
  const YAML::Node defaults = node["module_defaults"];
  if (defaults) rejectUnknownKeys(ctx, defaults, prefix + "module_defaults", kModuleKeys);
  if (defaults && defaults["routes"])
    ctx.fail(defaults["routes"], prefix + "module_defaults.routes", "routes name the holes of one module's sheets: give them per module");
  const YAML::Node mods = node["modules"];
  if (!mods) ctx.fail(node, prefix + "modules", "missing (a list of modules, base to tip)");
  if (!mods.IsSequence() || mods.size() == 0)
    ctx.fail(mods, prefix + "modules", fmt::format("expected a non-empty list of modules, got {}", describe(mods)));
  for (std::size_t k = 0; k < mods.size(); ++k) {
    const std::string path = fmt::format("{}modules[{}]", prefix, k);
    rejectUnknownKeys(ctx, mods[k], path, kModuleKeys);
    robot.modules.push_back(parseModule(ModuleView{ctx, mods[k], defaults, path, prefix + "module_defaults"}));
  }
  try {
    robot.validate();
  } catch (const InvalidParameter& e) {
    throw InvalidParameter(fmt::format("{}: {}{}", source, prefix, e.what()));
  }
  return robot;
}

Robot parseRobotYaml(const std::string& text, const std::string& source) {
  const YAML::Node root = detail::loadDocument(text, source, "robot file");
  return detail::locatedYamlErrors(source, [&] { return robotFromYaml(root, source, ""); });
}

Robot loadRobotFile(const std::string& path) { return parseRobotYaml(detail::readTextFile(path, "robot file"), path); }

std::string robotToYaml(const Robot& robot) {
  std::string out;
  out += fmt::format("name: {}\n", nlohmann::json(robot.name).dump());  // a JSON string is a YAML scalar
  out += fmt::format("gravity: [{}, {}, {}]        # m/s^2, base frame (z up)\n", robot.gravity.x(), robot.gravity.y(), robot.gravity.z());
  {  // written whatever it is: the defaults of a robot file are explicit in what cdcr writes
    const char* dist = robot.model.mass_distribution == MassDistribution::uniform  ? "uniform"
                       : robot.model.mass_distribution == MassDistribution::sheets ? "sheets"
                                                                                   : "auto";
    const char* type = robot.model.type == ModelType::cc ? "cc" : robot.model.type == ModelType::pcc ? "pcc" : "cosserat";
    out += fmt::format("model: {{type: {}, segments: {}, mass_distribution: {}, nodes: {}}}\n", type, robot.model.segments, dist,
                       robot.model.nodes);
  }
  out += "modules:                     # base to tip\n";
  for (const Module& m : robot.modules) {
    out += fmt::format("  - length: {}              # m\n", m.length);
    out += fmt::format("    plane_angle: {}         # rad\n", m.plane_angle);
    out += fmt::format("    mass: {}                # kg\n", m.mass);
    out += fmt::format("    inertia_x: {}           # kg m^2\n", m.inertia.x());
    out += fmt::format("    inertia_y: {}           # kg m^2\n", m.inertia.y());
    // inertia_z only where it is not the thin-plate rule's I_x + I_y (the reader's default, the
    // same double): written out, a derived value would stay fixed when I_x or I_y is changed
    // later (--set, a campaign's perturbation) and break the rule it came from.
    if (m.inertia.z() != m.inertia.x() + m.inertia.y()) out += fmt::format("    inertia_z: {}           # kg m^2\n", m.inertia.z());
    out += fmt::format("    bending_stiffness: {}   # E I_b, N m^2\n", m.bending_stiffness);
    out += fmt::format("    damping: {}             # N m s/rad\n", m.damping);
    out += fmt::format("    cable_distance: {}      # m\n", m.cable_distance);
    out += fmt::format("    bending_stiffness_out: {}   # E I out of the plane, N m^2 (0: not given; cosserat needs > 0)\n",
                       m.bending_stiffness_out);
    out += fmt::format("    torsional_stiffness: {}   # G J, N m^2 (0: not given; cosserat needs > 0)\n", m.torsional_stiffness);
    out += fmt::format("    friction_coefficient: {}   # cables in the sheets' holes (cosserat), -\n", m.friction_coefficient);
    if (m.sheets.count > 0) {
      out += fmt::format("    sheets: {{count: {}, mass: {}, inertia_x: {}, inertia_y: {}", m.sheets.count, m.sheets.mass,
                         m.sheets.inertia.x(), m.sheets.inertia.y());
      if (m.sheets.inertia.z() != m.sheets.inertia.x() + m.sheets.inertia.y()) out += fmt::format(", inertia_z: {}", m.sheets.inertia.z());
      if (!m.sheets.positions.empty()) out += fmt::format(", positions: [{}]", fmt::join(m.sheets.positions, ", "));
      out += "}   # kg, kg m^2, m\n";
    }
    if (!m.routes.empty()) {
      out += "    routes:                   # cosserat: the cables' holes in these sheets, [x, y] in m\n";
      for (const CableRoute& rt : m.routes) {
        std::vector<std::string> holes;
        holes.reserve(rt.holes.size());
        for (const Eigen::Vector2d& h : rt.holes) holes.push_back(fmt::format("[{}, {}]", h.x(), h.y()));
        out += fmt::format("      {}: [{}]\n", cableName(rt.cable), fmt::join(holes, ", "));
      }
    }
  }
  return out;
}

}  // namespace cdcr::io
