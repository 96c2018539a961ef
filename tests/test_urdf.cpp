// URDF import/export: the shared humanoid, round trips, and every malformed-input path.
#include <cstdio>
#include <fstream>

#include "test_utils.hpp"

using namespace mcmotion;

namespace {
std::string robot(const std::string& body) { return "<robot name=\"r\">" + body + "</robot>"; }
const char* kLink =
    "<link name=\"%s\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" "
    "izz=\"1\"/></inertial></link>";
std::string link(const std::string& n) {
  char buf[512];
  std::snprintf(buf, sizeof buf, kLink, n.c_str());
  return buf;
}
std::string joint(const std::string& n, const std::string& type, const std::string& parent, const std::string& child) {
  return "<joint name=\"" + n + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"2\"/></joint>";
}
// Expects load_from_string to throw invalid_argument with `fragment` in the message.
void expect_error(const std::string& xml, const std::string& fragment) {
  try {
    urdf::load_from_string(xml);
    ADD_FAILURE() << "no exception; expected '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}
double max_rnea_difference(const Model& a, const Model& b, int trials = 5) {
  Data da(a), db(b);
  std::mt19937 rng(3);
  double err = 0;
  for (int k = 0; k < trials; ++k) {
    const Eigen::VectorXd q = test::random_vector(a.nv(), rng, 1.5), v = test::random_vector(a.nv(), rng),
                          acc = test::random_vector(a.nv(), rng);
    err = std::max(err, (rnea(a, da, q, v, acc) - rnea(b, db, q, v, acc)).cwiseAbs().maxCoeff());
  }
  return err;
}
}  // namespace

TEST(Urdf, LoadsTheSharedHumanoid) {
  const Model m = test::human38();
  EXPECT_EQ(m.name, "human38");
  EXPECT_EQ(m.nv(), 38);
  EXPECT_EQ(m.nbodies(), 34);  // world + pelvis + 32 revolute bodies (spherical joints are chains here)
  EXPECT_EQ(m.joint(m.joint_id("root_joint")).type, JointType::Floating);
  EXPECT_EQ(m.idx_v("root_joint"), 0);
  EXPECT_EQ(m.idx_v("root_joint_rz"), 5);
  EXPECT_NEAR(m.total_mass(), 75.0, 1e-3);
  const int k = m.idx_v("l_knee");
  EXPECT_EQ(m.coordinate_name(k), "l_knee");
  EXPECT_NEAR(m.upper_position_limit()[k], 3.14159, 1e-12);
  EXPECT_NEAR(m.effort_limit()[k], 1000.0, 1e-12);
  EXPECT_TRUE(m.in_subtree(m.body_id("l_thigh"), m.body_id("l_foot")));
  EXPECT_FALSE(m.in_subtree(m.body_id("l_thigh"), m.body_id("r_foot")));
}

TEST(Urdf, FusingLightChainsGivesNativeSphericalJoints) {
  const Model chains = test::human38();
  urdf::LoadOptions opt;
  opt.fuse_mass_threshold = 1e-5;  // the 1e-6 kg intermediate links of human38
  const Model fused = urdf::load(test::data_path("human38.urdf"), opt);
  EXPECT_EQ(fused.nv(), 38);
  // world, pelvis, torso, head, 2 x (upper arm, elbow link, forearm, hand), 2 x (thigh, shank, foot)
  EXPECT_EQ(fused.nbodies(), 18);
  EXPECT_EQ(fused.joint(fused.joint_id("l_shoulder")).type, JointType::Spherical);
  EXPECT_EQ(fused.idx_v("l_shoulder_y"), chains.idx_v("l_shoulder_y"));
  // Only the 1e-6 kg links moved: the dynamics agree to that order.
  EXPECT_LT(max_rnea_difference(chains, fused), 1e-4);
  EXPECT_NEAR(fused.total_mass(), chains.total_mass(), 1e-12);
}

TEST(Urdf, ExportThenLoadGivesTheSameDynamics) {
  for (const Model& m : {sample_models::all_joints_tree(5, 6), test::human38()}) {
    const std::string xml = urdf::to_string(m);
    const Model back = urdf::load_from_string(xml);
    ASSERT_EQ(back.nv(), m.nv());
    EXPECT_EQ(back.nbodies(), m.nbodies()) << "native joints are rebuilt from their exported chains";
    for (int k = 0; k < m.nv(); ++k) {
      EXPECT_EQ(back.coordinate_name(k), m.coordinate_name(k));
      EXPECT_EQ(back.lower_position_limit()[k], m.lower_position_limit()[k]);
      EXPECT_EQ(back.effort_limit()[k], m.effort_limit()[k]);
    }
    EXPECT_LT(max_rnea_difference(m, back), 1e-10);
    for (const auto& f : m.frames()) {
      ASSERT_TRUE(back.has_frame(f.name)) << f.name;
    }
    for (int b = 1; b < m.nbodies(); ++b) {
      EXPECT_EQ(back.body_name(b), m.body_name(b));
      EXPECT_EQ(back.joint(b).type, m.joint(b).type);
      EXPECT_TRUE(back.joint_placement(b).isApprox(m.joint_placement(b), 1e-14)) << m.body_name(b);
    }
  }
}

TEST(Urdf, SaveIsAtomicAndLoadable) {
  const Model m = sample_models::all_joints_tree(2, 3);
  const std::string path = testing::TempDir() + "/mcmotion_export.urdf";
  urdf::save(m, path);
  EXPECT_LT(max_rnea_difference(m, urdf::load(path)), 1e-10);
  std::ifstream tmp(path + ".tmp");
  EXPECT_FALSE(tmp.good());
  std::remove(path.c_str());
}

TEST(Urdf, RootOptions) {
  const std::string xml = robot(link("a") + link("b") + joint("j", "revolute", "a", "b"));
  EXPECT_EQ(urdf::load_from_string(xml).nv(), 7);
  urdf::LoadOptions fixed;
  fixed.floating_base = false;
  const Model m = urdf::load_from_string(xml, fixed);
  EXPECT_EQ(m.nv(), 1);
  EXPECT_TRUE(m.has_frame("a"));
  EXPECT_NEAR(m.total_mass(), 2.0, 1e-12);  // a is welded to the world; its mass stays on body 0
  // A root named world is the world (ROS convention).
  const Model w =
      urdf::load_from_string(robot("<link name=\"world\"/>" + link("b") + joint("j", "continuous", "world", "b")));
  EXPECT_EQ(w.nv(), 1);
  EXPECT_TRUE(std::isinf(w.upper_position_limit()[0]));
  // Fixed joints merge the child into the parent body and keep it as a frame.
  const Model f = urdf::load_from_string(
      robot(link("a") + link("b") + link("c") + joint("j", "revolute", "a", "b") + joint("weld", "fixed", "b", "c")));
  EXPECT_EQ(f.nbodies(), 3);
  EXPECT_EQ(f.frame(f.frame_id("c")).body, f.body_id("b"));
  EXPECT_NEAR(f.inertia(f.body_id("b")).mass, 2.0, 1e-12);
}

TEST(Urdf, BadInputGetsClearErrors) {
  EXPECT_THROW(urdf::load("/nonexistent/robot.urdf"), std::invalid_argument);
  expect_error("<robot name=\"r\"><link name=\"a\"></robot>", "malformed XML");
  expect_error("<notarobot/>", "no <robot>");
  expect_error(robot(""), "no link");
  expect_error(robot(link("a") + link("b") + joint("j", "ball", "a", "b")), "unknown joint type 'ball'");
  expect_error(robot(link("a") + link("b") + joint("j", "planar", "a", "b")), "unsupported joint type 'planar'");
  expect_error(
      robot(link("a") + link("b") + link("c") + joint("j1", "revolute", "a", "c") + joint("j2", "revolute", "b", "c")),
      "link 'c' has two parents (joints 'j1' and 'j2')");
  expect_error(robot(link("a") + link("b") + joint("j1", "revolute", "a", "b") + joint("j2", "revolute", "b", "a")),
               "no root link: the joints form a cycle");
  expect_error(robot(link("r") + link("a") + link("b") + joint("j0", "revolute", "r", "x")), "missing child link 'x'");
  expect_error(robot(link("a") + link("b") + joint("j", "revolute", "ghost", "b")),
               "joint 'j': missing parent link 'ghost'");
  expect_error(
      robot(link("a") + link("b") + link("c") + joint("j1", "revolute", "a", "b") + joint("j2", "revolute", "c", "c")),
      "cycle");
  expect_error(robot(link("a") + link("b")), "several root links");
  expect_error(robot(link("a") + link("a")), "duplicate link name 'a'");
  expect_error(robot("<link name=\"n\"><inertial><mass value=\"-2\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" "
                     "iyz=\"0\" izz=\"1\"/></inertial></link>"),
               "link 'n': negative mass");
  expect_error(robot("<link name=\"n\"><inertial><mass value=\"2\"/><inertia ixx=\"-1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" "
                     "iyz=\"0\" izz=\"1\"/></inertial></link>"),
               "link 'n': rotational inertia is not positive definite");
  expect_error(robot("<link name=\"n\"><inertial><mass value=\"abc\"/></inertial></link>"),
               "link 'n' mass: not a decimal number 'abc'");
  expect_error(robot("<link name=\"n\"><inertial><mass value=\"nan\"/></inertial></link>"), "not a decimal number");
  expect_error(
      robot(link("a") + link("b") +
            "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><origin xyz=\"0 1\"/></joint>"),
      "joint 'j' origin xyz: expected 3 numbers");
  expect_error(robot(link("a") + link("b") + "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/></joint>"),
               "joint 'j': missing <child");
  expect_error(
      robot(link("a") + link("b") +
            "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 0\"/></joint>"),
      "joint 'j': zero axis");
  expect_error(robot(link("a") + link("b") +
                     "<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><limit lower=\"1\" "
                     "upper=\"-1\"/></joint>"),
               "lower limit above upper limit");
}
