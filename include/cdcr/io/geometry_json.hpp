// geometry.json of a run folder: the robot as run and the layout of its drawing, for the
// 3D viewer (`cdcr view`, docs/viewer.md).
//
// The layout names the backbone *nodes* (module, arc length) at which the shape is needed
// and what is attached to them: the cross-shaped sheets (arm directions and sizes in the
// node's frame) and the cable holes (offsets in the node's frame). The frames at the nodes
// are the library's backbonePose for each output sample, evaluated by the viewer through
// the Python module; nothing of the model is computed again in the browser. A model with
// more shape detail (sub-segments, rod nodes) only lists more nodes.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cdcr/model/robot.hpp"

namespace cdcr::io {

/// Something attached rigidly to a node: its position (or direction) in the node's frame.
struct NodeAttachment {
  int node = 0;                                      ///< index into DrawingLayout::nodes
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< [m] in the node frame
};

struct SheetDrawing {
  int node = 0;                    ///< the sheet's centre is this node
  Eigen::Vector3d arm_a{1, 0, 0};  ///< unit direction of the first arm, node frame (the bending direction)
  Eigen::Vector3d arm_b{0, 1, 0};  ///< unit direction of the second arm, node frame
  double half_span = 0.0;          ///< centre to arm end [m]
  double arm_width = 0.0;          ///< [m]
  double thickness = 0.0;          ///< along the backbone [m]
};

struct CableDrawing {
  std::string name;                   ///< "<k>_<j>" as in the time series' F<k>_<j>
  std::vector<NodeAttachment> holes;  ///< base to anchor: the holes it runs through
};

struct DrawingLayout {
  std::string model;  ///< the shape model the nodes belong to: "constant-curvature"
  struct Node {
    int module = 0;  ///< 0-based
    double s = 0.0;  ///< arc length within the module [m]
  };
  std::vector<Node> nodes;       ///< module by module, base to tip, s increasing
  double backbone_radius = 0.0;  ///< of the tube drawn through the nodes [m]
  std::vector<SheetDrawing> sheets;
  std::vector<CableDrawing> cables;
  SheetDrawing base;  ///< the base plate (at node 0)
};

/// Sheets per module when the robot description does not say: the paper's robot has fifteen,
/// evenly spaced, the last at the module's tip (Djedili et al. 2025, Sec. 2).
inline constexpr int kDefaultSheetsPerModule = 15;

/// The drawing of a constant-curvature robot: per module the nodes s = l_k i / S, i = 0..S;
/// a sheet at each i >= 1 with arms along Rz(phi_k) x and Rz(phi_k) y (the paper's sheets are
/// 48 mm across for d = 46 mm: half span 24/46 d_k, 3.4 mm thick, capped at half the spacing);
/// cable (k, j) through the base and every sheet of modules 1..k at +/- (d_k/2) Rz(phi_k) x
/// (j = 1: +, the side that shortens for theta_k > 0, as cableLengths()).
DrawingLayout drawingLayout(const Robot& robot, int sheets_per_module = kDefaultSheetsPerModule);

/// geometry.json: format, version, units, the robot (every field, SI; rebuilds it exactly),
/// `state` (the columns of the run's table that hold q: theta1..thetaN) and the layout.
/// Written by every run writer next to its table (docs/viewer.md). A static sweep names the
/// cables that carry its swept tension (0-based indices; `swept_cables`, by name).
/// `rod_state`: for the cosserat model, whether the table holds the strain rod's coordinates
/// (a dynamics run) or only the module angles and twists (a static sweep by shooting, which
/// the viewer does not draw).
std::string geometryJson(const Robot& robot, const std::vector<int>& swept_cables = {}, bool rod_state = true);

}  // namespace cdcr::io
