// Our URDF export read by urdfdom, the parser ROS tools use (DART and Pinocchio's parser follow the same
// rules): every exported model parses, and urdfdom's masses, inertias, joint types, axes and limits equal
// ours (issue 20: the floating base's prismatic joints once had no <limit>, which urdfdom rejects).
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <mcmotion/mcmotion.hpp>

#include <mcmotion/spt/problem.hpp>

namespace spt = mcmotion::spt;

namespace {
using mcmotion::JointType;
using mcmotion::Model;

struct Named {
  std::string what;
  Model model;
};

std::vector<Named> exported_models() {
  namespace sm = mcmotion::sample_models;
  std::vector<Named> ms = {{"pendulum", sm::pendulum(1.3, 0.7, 0.02)},
                           {"double_pendulum", sm::double_pendulum()},
                           {"free_body", sm::free_body(2.0, Eigen::Vector3d(0.1, -0.2, 0.3))},
                           {"all_joints_tree", sm::all_joints_tree(5, 4)},
                           {"human38", mcmotion::urdf::load(std::string(MCMOTION_TEST_DATA_DIR) + "/human38.urdf")}};
  for (const auto sex : {mcmotion::human::Sex::Male, mcmotion::human::Sex::Female}) {
    mcmotion::human::Subject s;
    s.sex = sex, s.mass = sex == mcmotion::human::Sex::Male ? 82.0 : 61.0, s.height = 1.68;
    ms.push_back({"human", mcmotion::human::build_model(s).model});
  }
  ms.push_back({"spt", spt::build_human(spt::Config{}).model});  // the study's subject (results/model.urdf)
  return ms;
}

void expect_inertial_equal(const ::urdf::InertialSharedPtr& in, const mcmotion::Inertia& I, const std::string& name) {
  ASSERT_TRUE(in) << name;
  EXPECT_EQ(in->mass, I.mass) << name;
  EXPECT_EQ(in->origin.position.x, I.lever.x()) << name;
  EXPECT_EQ(in->origin.position.y, I.lever.y()) << name;
  EXPECT_EQ(in->origin.position.z, I.lever.z()) << name;
  const Eigen::Matrix3d& J = I.inertia;
  EXPECT_EQ(in->ixx, J(0, 0)) << name;
  EXPECT_EQ(in->ixy, J(0, 1)) << name;
  EXPECT_EQ(in->ixz, J(0, 2)) << name;
  EXPECT_EQ(in->iyy, J(1, 1)) << name;
  EXPECT_EQ(in->iyz, J(1, 2)) << name;
  EXPECT_EQ(in->izz, J(2, 2)) << name;
}

void expect_joint_equal(const Model& m, const ::urdf::ModelInterface& u, const std::string& name,
                        const Eigen::Vector3d& axis, int k, bool translation) {
  const ::urdf::JointConstSharedPtr j = u.getJoint(name);
  ASSERT_TRUE(j) << name;
  const double lo = m.lower_position_limit()[k], up = m.upper_position_limit()[k];
  const int type = translation                              ? ::urdf::Joint::PRISMATIC
                   : std::isfinite(lo) && std::isfinite(up) ? ::urdf::Joint::REVOLUTE
                                                            : ::urdf::Joint::CONTINUOUS;
  EXPECT_EQ(j->type, type) << name;
  EXPECT_NEAR((Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z) - axis).norm(), 0.0, 1e-15) << name;
  if (type == ::urdf::Joint::CONTINUOUS) return;
  ASSERT_TRUE(j->limits) << name;
  const double max = std::numeric_limits<double>::max();
  EXPECT_EQ(j->limits->lower, std::isfinite(lo) ? lo : -max) << name;
  EXPECT_EQ(j->limits->upper, std::isfinite(up) ? up : max) << name;
  EXPECT_EQ(j->limits->effort, std::isfinite(m.effort_limit()[k]) ? m.effort_limit()[k] : max) << name;
  EXPECT_EQ(j->limits->velocity, std::isfinite(m.velocity_limit()[k]) ? m.velocity_limit()[k] : max) << name;
}
}  // namespace

TEST(UrdfUrdfdom, EveryExportedModelParsesWithOurMassesInertiasAndAxes) {
  for (const Named& n : exported_models()) {
    SCOPED_TRACE(n.what);
    const Model& m = n.model;
    const ::urdf::ModelInterfaceSharedPtr u = ::urdf::parseURDF(mcmotion::urdf::to_string(m));
    ASSERT_TRUE(u) << "urdfdom rejected the export of " << n.what;
    EXPECT_EQ(u->getName(), m.name);
    EXPECT_EQ(u->getRoot()->name, "world");
    std::vector<::urdf::LinkSharedPtr> links;
    u->getLinks(links);
    double total = 0.0;
    for (const auto& l : links) {
      if (l->name == "world") continue;
      ASSERT_TRUE(l->inertial) << l->name << ": a link without <inertial> is 1 kg in DART";
      total += l->inertial->mass;
    }
    EXPECT_NEAR(total, m.total_mass(), 1e-12 * m.total_mass());
    for (int i = 1; i < m.nbodies(); ++i) {
      expect_inertial_equal(u->getLink(m.body_name(i))->inertial, m.inertia(i), m.body_name(i));
      const auto& jm = m.joint(i);
      if (jm.nv == 1) {
        expect_joint_equal(m, *u, m.joint_name(i), jm.axes.col(0), jm.idx_v, jm.type == JointType::Prismatic);
        continue;
      }
      for (int k = 0; k < jm.nv; ++k) {
        const bool translation = jm.type == JointType::Floating && k < 3;
        const Eigen::Vector3d axis =
            translation ? Eigen::Vector3d::Unit(k) : Eigen::Vector3d(jm.axes.col(k - (jm.nv - 3)));
        expect_joint_equal(m, *u, m.coordinate_name(jm.idx_v + k), axis, jm.idx_v + k, translation);
      }
    }
    for (const auto& f : m.frames()) {
      if (f.type == mcmotion::FrameType::Body) continue;
      const ::urdf::LinkConstSharedPtr l = u->getLink(f.name);
      ASSERT_TRUE(l) << f.name;
      EXPECT_EQ(l->getParent()->name, f.body == 0 ? "world" : m.body_name(f.body));
      EXPECT_EQ(l->inertial->mass, 0.0);
    }
  }
}
