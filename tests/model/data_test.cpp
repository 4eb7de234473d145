// The workspace (model/data.hpp): sized for its robot, complete and independent when copied,
// and refused by the algorithms for a robot of another size.
#include "cdcr/model/data.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "cdcr/dynamics/dynamics.hpp"
#include "cdcr/kinematics/kinematics.hpp"
#include "test_support.hpp"

namespace cdcr {
namespace {

TEST(Data, EveryFieldIsSizedForItsRobot) {
  for (const test::NamedRobot& nr : test::invariantRobots()) {
    const Data d(nr.robot);
    const int n = nr.robot.nq();
    EXPECT_EQ(d.nq, n);
    for (const auto* v :
         {&d.base_position, &d.tip_position, &d.com, &d.axis, &d.tip_column, &d.tip_column_d, &d.com_column, &d.com_column_d})
      EXPECT_EQ(static_cast<int>(v->size()), n) << nr.name;
    EXPECT_EQ(static_cast<int>(d.inertia_world.size()), n);
    ASSERT_EQ(static_cast<int>(d.com_jacobian.size()), n);
    EXPECT_EQ(d.com_jacobian[0].cols(), n);
    EXPECT_EQ(d.mid_angular_jacobian[0].cols(), n);
    EXPECT_EQ(d.M.rows(), n);
    EXPECT_EQ(d.M.cols(), n);
    for (const Eigen::VectorXd* v : {&d.c, &d.K, &d.tau, &d.qdd}) EXPECT_EQ(v->size(), n);
    EXPECT_EQ(static_cast<int>(d.dM.size()), n);
    EXPECT_EQ(d.dK.rows(), n);
    EXPECT_EQ(d.C.rows(), n);
    EXPECT_EQ(d.work_a.cols(), n);
    // The plane-angle cache starts empty (NaN equals no angle), so the first use fills it.
    for (double a : d.plane_angle) EXPECT_TRUE(std::isnan(a));
  }
}

TEST(Data, CopiesAreCompleteAndIndependent) {
  const Robot r = test::irregularRobot(4, 3);
  Data a(r);
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(4, -0.4, 0.6), qd = Eigen::VectorXd::Constant(4, 0.7),
                        Q = Eigen::VectorXd::Constant(4, 0.01);
  const Eigen::VectorXd first = forwardDynamics(r, a, q, qd, Q);
  Data b = a;  // one per thread is made by copying
  EXPECT_EQ(forwardDynamics(r, b, q, qd, Q), first);
  forwardDynamics(r, a, -q, qd, Q);  // a moves on; b keeps its own numbers
  EXPECT_EQ(b.qdd, first);
  EXPECT_NE(a.qdd, first);
}

TEST(Data, AWorkspaceOfAnotherRobotIsRefused) {
  Data small(test::irregularRobot(2, 1));
  const Robot big = test::irregularRobot(3, 1);
  EXPECT_THROW(forwardKinematics(big, small, Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

}  // namespace
}  // namespace cdcr
