// The plants of the cc and pcc models (include/cdcr/plant/plant.hpp).
#include "cdcr/plant/plant.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>

#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/kinematics/kinematics.hpp"
#include "cdcr/kinematics/model_range.hpp"
#include "cdcr/model/data.hpp"
#include "cdcr/models/pcc.hpp"
#include "cdcr/models/strain_rod.hpp"

namespace cdcr {

std::vector<std::string> Plant::stateColumns() const {
  std::vector<std::string> names;
  const bool angles = nq() == nmodules();
  std::vector<int> count(static_cast<std::size_t>(nmodules()), 0);
  for (int i = 0; i < nq(); ++i) {
    const int k = moduleOf(i);
    const int j = ++count[static_cast<std::size_t>(k)];
    names.push_back(angles ? "theta" + std::to_string(k + 1) : "q" + std::to_string(k + 1) + "_" + std::to_string(j));
  }
  return names;
}

const char* deformationName(Deformation d) {
  switch (d) {
    case Deformation::out_of_plane: return "out-of-plane";
    case Deformation::twist: return "torsion";
    case Deformation::in_plane: break;
  }
  return "in-plane";
}

bool Plant::damped() const {
  for (const Module& m : robot_.modules)
    if (m.damping > 0) return true;
  return false;
}

namespace {

// The paper's model: one constant-curvature arc per module (dynamics.hpp, kinematics.hpp).
class CcPlant final : public Plant {
 public:
  explicit CcPlant(const Robot& robot) : Plant(robot), data_(robot_) {
    input_matrix_ = -cableLengthJacobian(robot_).transpose();
    angle_matrix_ = Eigen::MatrixXd::Identity(robot_.nq(), robot_.nq());
  }
  std::unique_ptr<Plant> clone() const override { return std::make_unique<CcPlant>(robot_); }
  int nq() const override { return robot_.nq(); }
  const char* modelName() const override { return "cc"; }
  int moduleOf(int i) const override { return i; }

  void moduleAngles(Vec q, VecOut theta) const override { theta = q; }
  void moduleRates(Vec, Vec qd, VecOut dtheta) const override { dtheta = qd; }
  Eigen::VectorXd coordinatesOf(const Eigen::VectorXd& theta) const override { return theta; }
  Eigen::VectorXd ratesOf(const Eigen::VectorXd& dtheta) const override { return dtheta; }
  void moduleEnds(Vec q, std::vector<Eigen::Vector3d>& points) override {
    forwardKinematics(robot_, data_, q);
    points.assign(data_.tip_position.begin(), data_.tip_position.end());
  }
  Eigen::Vector3d tipPosition(Vec q) override { return tipPose(robot_, q).position; }
  void backbonePoints(Vec q, int k, const std::vector<double>& s, std::vector<Eigen::Vector3d>& p,
                      std::vector<Eigen::Matrix3d>& R) override {
    p.resize(s.size());
    R.resize(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) {
      const Pose pose = backbonePose(robot_, q, k, s[i]);
      p[i] = pose.position;
      R[i] = pose.rotation;
    }
  }

  const Eigen::VectorXd& forwardDynamics(Vec q, Vec qd, Vec Q) override { return cdcr::forwardDynamics(robot_, data_, q, qd, Q); }
  const Eigen::MatrixXd& massMatrix(Vec q) override { return computeMassMatrix(robot_, data_, q); }
  const Eigen::VectorXd& coriolisForces(Vec q, Vec qd) override { return computeCoriolis(robot_, data_, q, qd); }

  // With a tip load f the potential gains -f . p_tip: K -= J_tip^T f, where column l of J_tip
  // is u_l + w_l x (p_tip - r_l,tip) (module l turns the distal chain about its bending axis).
  const Eigen::VectorXd& potentialForces(Vec q, const Eigen::Vector3d& f) override {
    const Eigen::VectorXd& K = computePotentialForces(robot_, data_, q);
    if (f.isZero(0.0)) return K;
    forwardKinematics(robot_, data_, q);
    const int n = robot_.nq();
    const Eigen::Vector3d& tip = data_.tip_position[static_cast<std::size_t>(n - 1)];
    for (int l = 0; l < n; ++l) {
      const auto ls = static_cast<std::size_t>(l);
      data_.K(l) -= f.dot(data_.tip_column[ls] + data_.axis[ls].cross(tip - data_.tip_position[ls]));
    }
    return data_.K;
  }
  // ... and dK -= f . d^2 p_tip / dq_i dq_l: w_i x col_l(tip) for i < l, and
  // u'_l + w_l x (w_l x (p_tip - r_l,tip)) on the diagonal.
  const Eigen::MatrixXd& stiffnessMatrix(Vec q, const Eigen::Vector3d& f) override {
    const Eigen::MatrixXd& dK = computeStiffnessMatrix(robot_, data_, q);
    if (f.isZero(0.0)) return dK;
    forwardKinematics(robot_, data_, q);
    const int n = robot_.nq();
    const Eigen::Vector3d& tip = data_.tip_position[static_cast<std::size_t>(n - 1)];
    for (int l = 0; l < n; ++l) {
      const auto ls = static_cast<std::size_t>(l);
      const Eigen::Vector3d y = tip - data_.tip_position[ls], w = data_.axis[ls];
      const Eigen::Vector3d col = data_.tip_column[ls] + w.cross(y);
      data_.dK(l, l) -= f.dot(data_.tip_column_d[ls] + w.cross(w.cross(y)));
      for (int i = 0; i < l; ++i) {
        const double h = f.dot(data_.axis[static_cast<std::size_t>(i)].cross(col));
        data_.dK(i, l) -= h;
        data_.dK(l, i) -= h;
      }
    }
    return data_.dK;
  }
  void cableLengths(Vec q, VecOut L) const override { L = cdcr::cableLengths(robot_, q); }
  std::string outsideRange(Vec q, std::string_view verb) const override { return outsideModelRange(robot_, q, verb); }
  double kineticEnergy(Vec q, Vec qd) override { return cdcr::kineticEnergy(robot_, data_, q, qd); }
  double potentialEnergy(Vec q) override { return cdcr::potentialEnergy(robot_, data_, q); }

 private:
  Data data_;
};

// Piecewise constant curvature (models/pcc.hpp).
class PccPlant final : public Plant {
 public:
  explicit PccPlant(const Robot& robot) : Plant(robot), model_(robot_), data_(model_) {
    input_matrix_ = -model_.cableJacobian().transpose();
    angle_matrix_ = model_.moduleMap();
    // Segment j bends every cable through it by its angle: the cable's piece there is
    // h_j - delta_cj q_j long (delta_cj = dL_c/dq_j, the offset along the segment's bending
    // direction), positive for |q_j| < h_j / max_c |delta_cj|.
    range_.resize(model_.nq());
    for (int j = 0; j < model_.nq(); ++j) {
      const double delta = model_.cableJacobian().col(j).cwiseAbs().maxCoeff();
      range_(j) = delta > 0 ? model_.segments()[static_cast<std::size_t>(j)].length / delta : std::numeric_limits<double>::infinity();
    }
  }
  std::unique_ptr<Plant> clone() const override { return std::make_unique<PccPlant>(robot_); }
  int nq() const override { return model_.nq(); }
  const char* modelName() const override { return "pcc"; }
  int moduleOf(int i) const override { return model_.segments()[static_cast<std::size_t>(i)].module; }

  void moduleAngles(Vec q, VecOut theta) const override { theta.noalias() = model_.moduleMap() * q; }
  void moduleRates(Vec, Vec qd, VecOut dtheta) const override { dtheta.noalias() = model_.moduleMap() * qd; }
  Eigen::VectorXd coordinatesOf(const Eigen::VectorXd& theta) const override {
    Eigen::VectorXd q(model_.nq());
    for (int j = 0; j < model_.nq(); ++j) {
      const PccSegment& s = model_.segments()[static_cast<std::size_t>(j)];
      q(j) = theta(s.module) * s.length / robot_.modules[static_cast<std::size_t>(s.module)].length;
    }
    return q;
  }
  Eigen::VectorXd ratesOf(const Eigen::VectorXd& dtheta) const override { return coordinatesOf(dtheta); }
  void moduleEnds(Vec q, std::vector<Eigen::Vector3d>& points) override {
    pccKinematics(model_, data_, q);
    points.resize(static_cast<std::size_t>(model_.nmodules()));
    for (int k = 0; k < model_.nmodules(); ++k)
      points[static_cast<std::size_t>(k)] = data_.p[static_cast<std::size_t>(model_.firstSegment(k + 1))];
  }
  Eigen::Vector3d tipPosition(Vec q) override {
    pccKinematics(model_, data_, q);
    return data_.p[static_cast<std::size_t>(model_.nq())];
  }
  void backbonePoints(Vec q, int k, const std::vector<double>& s, std::vector<Eigen::Vector3d>& p,
                      std::vector<Eigen::Matrix3d>& R) override {
    pccKinematics(model_, data_, q);
    p.resize(s.size());
    R.resize(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) pccBackbonePoint(model_, data_, q, k, s[i], p[i], R[i]);
  }

  const Eigen::VectorXd& forwardDynamics(Vec q, Vec qd, Vec Q) override { return pccForwardDynamics(model_, data_, q, qd, Q); }
  const Eigen::MatrixXd& massMatrix(Vec q) override { return pccMassMatrix(model_, data_, q); }
  const Eigen::VectorXd& coriolisForces(Vec q, Vec qd) override { return pccCoriolis(model_, data_, q, qd); }
  const Eigen::VectorXd& potentialForces(Vec q, const Eigen::Vector3d& f) override { return pccPotentialForces(model_, data_, q, f); }
  const Eigen::MatrixXd& stiffnessMatrix(Vec q, const Eigen::Vector3d& f) override { return pccStiffnessMatrix(model_, data_, q, f); }
  void cableLengths(Vec q, VecOut L) const override { L = pccCableLengths(model_, q); }
  std::string outsideRange(Vec q, std::string_view verb) const override {
    for (int j = 0; j < model_.nq() && j < q.size(); ++j) {
      if (std::abs(q(j)) < range_(j)) continue;
      const int k = model_.segments()[static_cast<std::size_t>(j)].module, i = j - model_.firstSegment(k) + 1;
      return fmt::format(
          "q{}_{} = {:.4g} rad {} the model's range (|q| < h/|delta| = {:.4g} rad in segment {} of module {}, where a cable's length would "
          "turn negative)",
          k + 1, i, q(j), verb, range_(j), i, k + 1);
    }
    return {};
  }
  double kineticEnergy(Vec q, Vec qd) override { return pccKineticEnergy(model_, data_, q, qd); }
  double potentialEnergy(Vec q) override { return pccPotentialEnergy(model_, data_, q); }

 private:
  PccModel model_;
  PccData data_;
  Eigen::VectorXd range_;  // the range of each segment angle [rad]
};

// The cosserat model's dynamics: the strain rod (models/strain_rod.hpp), three coordinates per
// segment (alpha, theta, psi: out-of-plane bending, in-plane bending, twist).
class StrainRodPlant final : public Plant {
 public:
  explicit StrainRodPlant(const Robot& robot) : Plant(robot), model_(robot_), data_(model_) {
    input_matrix_ = -model_.cableJacobian().transpose();
    angle_matrix_ = model_.moduleMap();
  }
  std::unique_ptr<Plant> clone() const override { return std::make_unique<StrainRodPlant>(robot_); }
  int nq() const override { return model_.nq(); }
  const char* modelName() const override { return "cosserat"; }
  int moduleOf(int i) const override { return model_.pcc().segments()[static_cast<std::size_t>(i / 3)].module; }
  Deformation deformationOf(int i) const override {
    return i % 3 == 0 ? Deformation::out_of_plane : i % 3 == 1 ? Deformation::in_plane : Deformation::twist;
  }

  void moduleAngles(Vec q, VecOut theta) const override { theta.noalias() = model_.moduleMap() * q; }
  void moduleRates(Vec, Vec qd, VecOut dtheta) const override { dtheta.noalias() = model_.moduleMap() * qd; }
  Eigen::VectorXd coordinatesOf(const Eigen::VectorXd& theta) const override {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model_.nq());
    for (int j = 0; j < model_.nsegments(); ++j) {
      const PccSegment& s = model_.pcc().segments()[static_cast<std::size_t>(j)];
      q(3 * j + 1) = theta(s.module) * s.length / robot_.modules[static_cast<std::size_t>(s.module)].length;
    }
    return q;
  }
  Eigen::VectorXd ratesOf(const Eigen::VectorXd& dtheta) const override { return coordinatesOf(dtheta); }
  void moduleEnds(Vec q, std::vector<Eigen::Vector3d>& points) override {
    strainRodKinematics(model_, data_, q);
    points.resize(static_cast<std::size_t>(model_.nmodules()));
    for (int k = 0; k < model_.nmodules(); ++k)
      points[static_cast<std::size_t>(k)] = data_.p[static_cast<std::size_t>(model_.pcc().firstSegment(k + 1))];
  }
  Eigen::Vector3d tipPosition(Vec q) override {
    strainRodKinematics(model_, data_, q);
    return data_.p.back();
  }
  void backbonePoints(Vec q, int k, const std::vector<double>& s, std::vector<Eigen::Vector3d>& p,
                      std::vector<Eigen::Matrix3d>& R) override {
    strainRodKinematics(model_, data_, q);
    p.resize(s.size());
    R.resize(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) strainRodBackbonePoint(model_, data_, q, k, s[i], p[i], R[i]);
  }

  const Eigen::VectorXd& forwardDynamics(Vec q, Vec qd, Vec Q) override { return strainRodForwardDynamics(model_, data_, q, qd, Q); }
  const Eigen::MatrixXd& massMatrix(Vec q) override { return strainRodMassMatrix(model_, data_, q); }
  const Eigen::VectorXd& coriolisForces(Vec q, Vec qd) override {
    strainRodJacobians(model_, data_, q);
    return strainRodCoriolis(model_, data_, q, qd);
  }
  const Eigen::VectorXd& potentialForces(Vec q, const Eigen::Vector3d& f) override { return strainRodPotentialForces(model_, data_, q, f); }
  const Eigen::MatrixXd& stiffnessMatrix(Vec q, const Eigen::Vector3d& f) override { return strainRodStiffnessMatrix(model_, data_, q, f); }
  void cableLengths(Vec q, VecOut L) const override { L = strainRodCableLengths(model_, q); }
  // Every cable's piece along every segment it passes, h_j + dL_c/dphi_j . phi_j, stays
  // positive; the coordinate named is the segment's largest contributor.
  std::string outsideRange(Vec q, std::string_view verb) const override {
    const Eigen::MatrixXd& J = model_.cableJacobian();
    for (int j = 0; j < model_.nsegments() && 3 * j + 2 < q.size(); ++j) {
      const PccSegment& sg = model_.pcc().segments()[static_cast<std::size_t>(j)];
      for (int c = 0; c < J.rows(); ++c) {
        const Eigen::Vector3d dl = J.block<1, 3>(c, 3 * j).transpose(), phi = q.segment<3>(3 * j);
        if (sg.length + dl.dot(phi) > 0) continue;
        Eigen::Index worst = 0;
        dl.cwiseProduct(phi).minCoeff(&worst);
        const int k = sg.module, i = 3 * (j - model_.pcc().firstSegment(k)) + static_cast<int>(worst) + 1;
        return fmt::format(
            "q{}_{} = {:.4g} rad {} the model's range (cable {}_{} would have a negative length in segment {} of module {}: h + dL/dq . q "
            "= {:.4g} m)",
            k + 1, i, phi(worst), verb, c / 2 + 1, c % 2 + 1, j - model_.pcc().firstSegment(k) + 1, k + 1, sg.length + dl.dot(phi));
      }
    }
    return {};
  }
  double kineticEnergy(Vec q, Vec qd) override { return strainRodKineticEnergy(model_, data_, q, qd); }
  double potentialEnergy(Vec q) override { return strainRodPotentialEnergy(model_, data_, q); }

 private:
  StrainRodModel model_;
  StrainRodData data_;
};

}  // namespace

std::unique_ptr<Plant> makePlant(const Robot& robot) {
  robot.validate();
  switch (robot.model.type) {
    case ModelType::pcc: return std::make_unique<PccPlant>(robot);
    case ModelType::cosserat: return std::make_unique<StrainRodPlant>(robot);
    case ModelType::cc: break;
  }
  return std::make_unique<CcPlant>(robot);
}

}  // namespace cdcr
