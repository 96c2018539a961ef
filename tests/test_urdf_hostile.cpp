// URDF input a hostile user would write, and export other tools must read (issue 20): each case once
// crashed, overflowed or round-tripped wrongly.
#include <clocale>
#include <locale>

#include "test_utils.hpp"

using namespace mcmotion;

namespace {
std::string robot(const std::string& body) { return "<robot name=\"r\">" + body + "</robot>"; }
std::string body_link(const std::string& n, const std::string& mass = "1") {
  return "<link name=\"" + n + "\"><inertial><mass value=\"" + mass +
         "\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>";
}
std::string joint(const std::string& n, const std::string& type, const std::string& parent, const std::string& child,
                  const std::string& xyz = "0 0 0.1") {
  return "<joint name=\"" + n + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/><origin xyz=\"" + xyz + "\"/><axis xyz=\"0 1 0\"/></joint>";
}
std::string error_of(const std::string& xml) {
  try {
    urdf::load_from_string(xml);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}
#define EXPECT_ERROR(xml, fragment) EXPECT_PRED2(test::contains, error_of(xml), fragment)
}  // namespace

// A missing, empty or non-numeric <inertia> attribute once threw inside Eigen's comma initializer, whose
// destructor asserts: SIGABRT in any build without NDEBUG (the sanitizer job builds with asserts on).
TEST(UrdfHostile, BadInertiaAttributeIsAnErrorNotAnAbort) {
  const std::string head = "<link name=\"n\"><inertial><mass value=\"1\"/><inertia ";
  EXPECT_ERROR(robot(head + "ixx=\"1\"/></inertial></link>"), "link 'n' inertia ixy: missing value");
  EXPECT_ERROR(robot(head + "ixx=\"\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"),
               "link 'n' inertia ixx: empty value");
  EXPECT_ERROR(robot(head + "ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"one\" iyz=\"0\" izz=\"1\"/></inertial></link>"),
               "link 'n' inertia iyy: not a decimal number 'one'");
}

// The tree builder recursed once per link: 20 000 links overflowed an 8 MB stack in Release.
TEST(UrdfHostile, ChainOfAHundredThousandLinksLoads) {
  const int n = 100000;
  std::string xml = "<robot name=\"chain\">" + body_link("l0");
  xml.reserve(n * 260);
  for (int i = 1; i < n; ++i)
    xml += body_link("l" + std::to_string(i)) +
           joint("j" + std::to_string(i), "revolute", "l" + std::to_string(i - 1), "l" + std::to_string(i));
  xml += "</robot>";
  const Model m = urdf::load_from_string(xml);
  EXPECT_EQ(m.nbodies(), n + 1);
  EXPECT_EQ(m.nv(), n - 1 + 6);
  EXPECT_EQ(m.body_name(n), "l" + std::to_string(n - 1)) << "depth-first numbering as before";
  EXPECT_NEAR(m.total_mass(), n, 1e-6);
}

// Finite inputs whose products overflow: a fixed joint at 1e200 m once gave the parent a NaN inertia
// (rnea returned NaN); two 1.7e308 kg links an infinite total mass.
TEST(UrdfHostile, MagnitudesThatWouldOverflowAreRejected) {
  EXPECT_ERROR(robot(body_link("a") + body_link("b") + joint("w", "fixed", "a", "b", "1e200 0 0")),
               "fixed body 'b' placement: translation");
  EXPECT_ERROR(robot(body_link("a") + body_link("b") + joint("j", "revolute", "a", "b", "0 2e6 0")),
               "joint 'j' placement: translation");
  EXPECT_ERROR(robot(body_link("a", "1.7e308") + body_link("b", "1.7e308") + joint("j", "revolute", "a", "b")),
               "mass 1" /* 1.7e308 kg */);
  EXPECT_ERROR(robot(body_link("a", "1.7e308")), "kg limit");
  EXPECT_ERROR(robot(body_link("a", "1e999")), "link 'a' mass: out of the range of double '1e999'");
  // At the limits the model is usable: finite dynamics.
  const Model m = urdf::load_from_string(robot(body_link("a", "1e9") + body_link("b", "1e9") + body_link("c") +
                                               joint("j", "revolute", "a", "b", "0 0 1e6") +
                                               joint("w", "fixed", "b", "c", "1e6 0 0")));
  Data d(m);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(m.nv(), 0.3), v = q, a = q;
  EXPECT_TRUE(rnea(m, d, q, v, a).allFinite());
  EXPECT_TRUE(crba(m, d, q).allFinite());
}

// strtod read hexadecimal (mass="0x10" was 16 kg), inf and nan, and followed the C locale.
TEST(UrdfHostile, NumbersAreDecimalAndLocaleIndependent) {
  EXPECT_ERROR(robot(body_link("a", "0x10")), "link 'a' mass: not a decimal number '0x10'");
  EXPECT_ERROR(robot(body_link("a", "inf")), "not a decimal number 'inf'");
  EXPECT_ERROR(robot(body_link("a", "-nan")), "not a decimal number '-nan'");
  EXPECT_ERROR(robot(body_link("a", "1,5")), "not a decimal number '1,5'");
  EXPECT_ERROR(robot(body_link("a", "2kg")), "not a decimal number '2kg'");
  EXPECT_NEAR(urdf::load_from_string(robot(body_link("a", " +2.5e0 "))).total_mass(), 2.5, 0);
  // Under a decimal-comma locale (C and C++), loading and export still use '.'.
  struct Comma : std::numpunct<char> {
    char do_decimal_point() const override { return ','; }
  };
  const std::locale previous = std::locale::global(std::locale(std::locale::classic(), new Comma));
  const char* c_locale = std::setlocale(LC_NUMERIC, "de_DE.UTF-8");  // may not exist here; fine
  const Model m =
      urdf::load_from_string(robot(body_link("a", "2.5") + body_link("b", "0.5") + joint("j", "revolute", "a", "b")));
  const std::string xml = urdf::to_string(m);
  std::setlocale(LC_NUMERIC, "C");
  std::locale::global(previous);
  (void)c_locale;
  EXPECT_NEAR(m.total_mass(), 3.0, 1e-15);
  EXPECT_PRED2(test::contains, xml, "<mass value=\"2.5\"/>");
  EXPECT_NEAR(urdf::load_from_string(xml).total_mass(), 3.0, 1e-15);
}

// Names were written raw (a '"', '<' or '&' made the file not XML); a user link named like an invented
// chain link broke the round trip ("duplicate link name").
TEST(UrdfHostile, ExportEscapesNamesAndInventsDistinctOnes) {
  ModelBuilder b("r<&>\"'");
  const Inertia I(1.0, Eigen::Vector3d(0.01, 0, 0), Eigen::Matrix3d::Identity() * 0.1);
  const int base = b.add_joint(0, JointModel::floating(), SE3::Identity(), "root_joint", "base\"<&>'", I);
  const int s = b.add_joint(base, JointModel::spherical(), SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0.3)),
                            "sph", "root_joint_link2", I);
  b.add_joint(s, JointModel::revolute(Eigen::Vector3d::UnitZ()), SE3::Identity(), "sph_link1", "tip & tail", I);
  b.add_frame("root_joint_link1", s, SE3::Identity());
  b.add_frame("hand", base, SE3::Identity());
  b.add_fixed_body(s, SE3::Identity(), "hand_fixed", Inertia::Zero());
  const Model m = b.build();
  const std::string xml = urdf::to_string(m);
  EXPECT_PRED2(test::contains, xml, "name=\"base&quot;&lt;&amp;&gt;&apos;\"");
  const Model back = urdf::load_from_string(xml);
  ASSERT_EQ(back.nbodies(), m.nbodies());
  EXPECT_EQ(back.name, m.name);
  for (int i = 1; i < m.nbodies(); ++i) {
    EXPECT_EQ(back.body_name(i), m.body_name(i));
    EXPECT_EQ(back.joint(i).type, m.joint(i).type);
  }
  for (const auto& f : m.frames()) EXPECT_TRUE(back.has_frame(f.name)) << f.name;
  EXPECT_NEAR(back.total_mass(), m.total_mass(), 1e-14);
  // A name XML cannot hold is an error naming it, not a broken file.
  ModelBuilder bad;
  bad.add_joint(0, JointModel::revolute(Eigen::Vector3d::UnitZ()), SE3::Identity(), "j", std::string("a\x01z"), I);
  EXPECT_THROW(urdf::to_string(bad.build()), std::invalid_argument);
}

// urdfdom (ROS tools, DART, Pinocchio's parser) needs <limit> on prismatic and revolute joints; a bare
// massless <link/> is 1 kg in DART; "-0" was written in rpy and axis values.
TEST(UrdfHostile, ExportIsCompleteForOtherParsers) {
  const Model m = test::human38();
  const std::string xml = urdf::to_string(m);
  EXPECT_EQ(xml.find("-0 "), std::string::npos);
  EXPECT_EQ(xml.find("-0\""), std::string::npos);
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(xml.c_str()), tinyxml2::XML_SUCCESS);
  int links = 0, massless = 0;
  for (auto* l = doc.FirstChildElement("robot")->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    if (std::string(l->Attribute("name")) == "world") continue;
    ++links;
    const auto* in = l->FirstChildElement("inertial");
    ASSERT_NE(in, nullptr) << l->Attribute("name");
    ASSERT_NE(in->FirstChildElement("inertia"), nullptr);
    massless += in->FirstChildElement("mass")->DoubleAttribute("value") == 0.0;
  }
  EXPECT_GT(massless, 0);
  EXPECT_GT(links, m.nbodies() - 1);
  for (auto* j = doc.FirstChildElement("robot")->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const std::string type = j->Attribute("type");
    if (type != "revolute" && type != "prismatic") continue;
    const auto* lim = j->FirstChildElement("limit");
    ASSERT_NE(lim, nullptr) << j->Attribute("name");
    for (const char* k : {"lower", "upper", "effort", "velocity"}) EXPECT_NE(lim->Attribute(k), nullptr) << k;
  }
  // Unbounded limits come back unbounded; every limit exactly.
  const Model back = urdf::load_from_string(xml);
  for (int k = 0; k < m.nv(); ++k) {
    EXPECT_EQ(back.lower_position_limit()[k], m.lower_position_limit()[k]) << m.coordinate_name(k);
    EXPECT_EQ(back.upper_position_limit()[k], m.upper_position_limit()[k]);
    EXPECT_EQ(back.velocity_limit()[k], m.velocity_limit()[k]);
    EXPECT_EQ(back.effort_limit()[k], m.effort_limit()[k]);
  }
  EXPECT_TRUE(std::isinf(back.upper_position_limit()[0])) << "the floating base's x";
  // Our loader reads explicit zero-mass inertials (with or without <inertia>).
  EXPECT_EQ(urdf::load_from_string(robot("<link name=\"z\"><inertial><mass value=\"0\"/></inertial></link>" +
                                         body_link("b") + joint("j", "revolute", "z", "b")))
                .total_mass(),
            1.0);
}

// The world alone (found by the fuzzer: its harness took the largest |τ| of an empty vector): a model
// with no degree of freedom loads, has empty dynamics, and its URDF and MJCF exports load back.
TEST(UrdfHostile, TheWorldAloneIsAnEmptyModel) {
  const Model m = urdf::load_from_string("<robot name=\"r\"><link name=\"world\"/></robot>");
  EXPECT_EQ(m.nv(), 0);
  EXPECT_EQ(m.nbodies(), 1);
  Data d(m);
  EXPECT_EQ(rnea(m, d, Eigen::VectorXd(), Eigen::VectorXd(), Eigen::VectorXd()).size(), 0);
  EXPECT_EQ(urdf::load_from_string(urdf::to_string(m)).nv(), 0);
  EXPECT_PRED2(test::contains, mjcf::to_string(m), "<worldbody>");
}
