#include "cdcr/io/geometry_json.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "cdcr/io/provenance.hpp"
#include "cdcr/model/cable_route.hpp"
#include "cdcr/plant/plant.hpp"

namespace cdcr::io {
namespace {

using json = nlohmann::ordered_json;

// The paper's sheets (Sec. 2): 48 mm across, 3.4 mm thick, for cables d = 46 mm apart.
constexpr double kSheetSpanPerCableDistance = 24.0 / 46.0;  // half span / d
constexpr double kSheetThickness = 3.4e-3;                  // [m]
// Drawing choices (the paper gives no arm width; the backbone is a 26 x 0.6 mm strip).
constexpr double kArmWidthPerCableDistance = 0.15;
constexpr double kBackboneRadiusPerCableDistance = 0.035;

json vec3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json sheetJson(const SheetDrawing& s) {
  return {{"node", s.node},           {"arm_a", vec3(s.arm_a)},   {"arm_b", vec3(s.arm_b)},
          {"half_span", s.half_span}, {"arm_width", s.arm_width}, {"thickness", s.thickness}};
}

}  // namespace

DrawingLayout drawingLayout(const Robot& robot, int sheets_per_module) {
  if (sheets_per_module < 1) throw InvalidParameter("sheets_per_module: need at least 1, got " + std::to_string(sheets_per_module));
  const int S = sheets_per_module;
  DrawingLayout d;
  // The nodes are placed by the constant-curvature map of the module angles; a run of another
  // model says so, and the viewer refuses to draw it with the wrong shape.
  d.model = robot.model.type == ModelType::cc    ? "constant-curvature"
            : robot.model.type == ModelType::pcc ? "piecewise-constant-curvature"
                                                 : "cosserat";
  std::vector<int> first(robot.nq());  // node index of each module's s = 0
  for (int k = 0; k < robot.nq(); ++k) {
    first[k] = static_cast<int>(d.nodes.size());
    for (int i = 0; i <= S; ++i) d.nodes.push_back({k, i == S ? robot.modules[k].length : robot.modules[k].length * i / S});
  }
  auto sheetAt = [&](int k, int node) {
    const Module& m = robot.modules[k];
    SheetDrawing s;
    s.node = node;
    s.arm_a = {std::cos(m.plane_angle), std::sin(m.plane_angle), 0.0};
    s.arm_b = {-std::sin(m.plane_angle), std::cos(m.plane_angle), 0.0};
    s.half_span = kSheetSpanPerCableDistance * m.cable_distance;
    s.arm_width = kArmWidthPerCableDistance * m.cable_distance;
    s.thickness = std::min(kSheetThickness, 0.5 * m.length / S);
    return s;
  };
  double d_max = 0.0;
  for (int k = 0; k < robot.nq(); ++k) {
    d_max = std::max(d_max, robot.modules[k].cable_distance);
    for (int i = 1; i <= S; ++i) d.sheets.push_back(sheetAt(k, first[k] + i));
  }
  d.base = sheetAt(0, 0);
  d.backbone_radius = kBackboneRadiusPerCableDistance * d_max;
  // Every cable at its route's offset at each drawn sheet (model/cable_route.hpp: the straight
  // +-d/2 unless the robot routes it; the drawn sheets need not be the robot's).
  for (int k = 0; k < robot.nq(); ++k)
    for (int j = 0; j < 2; ++j) {
      CableDrawing c;
      c.name = cableName(2 * k + j);
      const CablePath path = cablePath(robot, 2 * k + j);
      c.holes.push_back({0, path.at(0.0)});  // the base plate
      double base = 0.0;
      for (int mod = 0; mod <= k; ++mod) {
        for (int i = 1; i <= S; ++i) c.holes.push_back({first[mod] + i, path.at(base + d.nodes[first[mod] + i].s)});
        base += robot.modules[mod].length;
      }
      d.cables.push_back(std::move(c));
    }
  return d;
}

std::string geometryJson(const Robot& robot, const std::vector<int>& swept_cables, bool rod_state) {
  const DrawingLayout d = drawingLayout(robot);
  json j;
  j["format"] = "cdcr-geometry";
  j["version"] = 1;
  j["units"] = "SI: m, kg, s, N, rad";
  j["model"] = d.model;
  json mods = json::array();
  const bool rod = robot.model.type == ModelType::cosserat && rod_state;
  for (const Module& m : robot.modules) {
    mods.push_back({{"length", m.length},
                    {"plane_angle", m.plane_angle},
                    {"mass", m.mass},
                    {"inertia", vec3(m.inertia)},
                    {"bending_stiffness", m.bending_stiffness},
                    {"damping", m.damping},
                    {"cable_distance", m.cable_distance}});
    if (rod) {  // the strain rod's plant needs these to be built (and its sheets' rotary inertia)
      mods.back()["bending_stiffness_out"] = m.bending_stiffness_out;
      mods.back()["torsional_stiffness"] = m.torsional_stiffness;
      mods.back()["sheets"] = {
          {"count", m.sheets.count}, {"mass", m.sheets.mass}, {"inertia", vec3(m.sheets.inertia)}, {"positions", m.sheets.positions}};
    }
  }
  // A robot that carries a preset's name but differs from it is "<name> (modified)", as in summary.json.
  j["robot"] = {{"name", robotLabel(robot)}, {"gravity", vec3(robot.gravity)}, {"modules", mods}};
  // The shape's resolution (the masses do not move the nodes).
  if (robot.model.type == ModelType::pcc) j["robot"]["model"] = {{"type", "pcc"}, {"segments", robot.model.segments}};
  if (rod) j["robot"]["model"] = {{"type", "cosserat"}, {"segments", robot.model.segments}};
  json state = json::array();
  if (robot.model.type == ModelType::cosserat && !rod)  // a static sweep by shooting: module angles only, not drawn
    for (int k = 1; k <= robot.nq(); ++k) state.push_back("theta" + std::to_string(k));
  else
    for (const std::string& c : makePlant(robot)->stateColumns()) state.push_back(c);
  j["state"] = state;
  json nodes = json::array();
  for (const DrawingLayout::Node& n : d.nodes) nodes.push_back({{"module", n.module + 1}, {"s", n.s}});
  j["nodes"] = nodes;
  j["backbone_radius"] = d.backbone_radius;
  j["base"] = sheetJson(d.base);
  json sheets = json::array();
  for (const SheetDrawing& s : d.sheets) sheets.push_back(sheetJson(s));
  j["sheets"] = sheets;
  json cables = json::array();
  for (const CableDrawing& c : d.cables) {
    json holes = json::array();
    for (const NodeAttachment& h : c.holes) holes.push_back({{"node", h.node}, {"offset", vec3(h.offset)}});
    cables.push_back({{"name", c.name}, {"holes", holes}});
  }
  j["cables"] = cables;
  if (!swept_cables.empty()) {
    json swept = json::array();
    for (int c : swept_cables) swept.push_back(cableName(c));
    j["swept_cables"] = swept;
  }
  return j.dump(1) + "\n";
}

}  // namespace cdcr::io
