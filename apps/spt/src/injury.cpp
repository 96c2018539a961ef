// The definitions of <mcmotion/spt/injury.hpp> (the contracts are in the header).
#include <mcmotion/human/passive_moments.hpp>
#include <mcmotion/spt/injury.hpp>

#include <algorithm>
#include <set>

namespace mcmotion::spt {
namespace {
Eigen::VectorXd to_vector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}
}  // namespace

std::vector<Eigen::VectorXd> blended_postures(const Eigen::VectorXd& from, const Eigen::VectorXd& to) {
  std::vector<Eigen::VectorXd> path;
  for (double w : {0.0, 0.25, 0.5, 0.75, 1.0}) path.push_back((1 - w) * from + w * to);
  return path;
}

std::vector<std::string> joint_coordinates(const mcmotion::Model& model, const std::string& name,
                                           const std::string& where) {
  auto sided = [](std::initializer_list<const char*> suffixes) {
    std::vector<std::string> out;
    for (const char* side : {"l_", "r_"})
      for (const char* s : suffixes) out.push_back(std::string(side) + s);
    return out;
  };
  if (name == "knees") return sided({"knee"});
  if (name == "ankles") return sided({"ankle_dorsiflexion", "ankle_inversion", "ankle_rotation"});
  if (name == "hips") return sided({"hip_flexion", "hip_abduction", "hip_rotation"});
  if (name == "trunk") return {"lumbar_flexion", "lumbar_bending", "lumbar_rotation"};
  if (model.has_coordinate(name)) {
    if (model.joint(model.coordinate_body(model.idx_v(name))).type == mcmotion::JointType::Floating)
      throw std::invalid_argument(where + ": '" + name + "' is a floating-base coordinate, not a joint");
    return {name};
  }
  throw std::invalid_argument(where + ": no joint group or coordinate called '" + Config::printable(name) +
                              "' (knees, ankles, hips, trunk, or a coordinate of the model such as l_hip_flexion)");
}

ConstantTorqueSet constant_torque_set(const mcmotion::Model& model, const Scenario& sc, std::size_t index,
                                      const std::string& knees) {
  const std::string where = "scenarios[" + std::to_string(index) + "].passive";
  std::vector<std::string> names;
  std::vector<double> targets;
  if (sc.knee_torque)
    for (const char* k : {"l_knee", "r_knee"}) {
      names.push_back(k);
      targets.push_back(knees == "passive" ? 0.0 : -*sc.knee_torque);  // extension positive -> flexion-positive
    }
  for (const std::string& group : sc.passive)
    for (const std::string& n : joint_coordinates(model, group, where)) {
      if (std::find(names.begin(), names.end(), n) != names.end())
        throw std::invalid_argument(where + ": '" + n + "' is named twice (or is a knee with a knee_torque)");
      names.push_back(n);
      targets.push_back(0.0);
    }
  ConstantTorqueSet s;
  s.names = names;
  s.targets = to_vector(targets);
  return s;
}

ConstantTorqueSplit split_constant_torque(const mcmotion::Model& model, const std::vector<mcmotion::Contact>& contacts,
                                          const ConstantTorqueSet& set,
                                          const std::vector<Eigen::VectorXd>& configurations, const Config& c,
                                          const std::string& where) {
  ConstantTorqueSplit out;
  out.rank = mcmotion::analyze_constant_torque_rows(model, contacts, set.names, configurations);
  if (!out.rank.base_ok) throw std::invalid_argument(where + ": " + out.rank.message);
  if (!out.rank.uncarried.empty() && c.injury.uncarried == "refuse")
    throw std::invalid_argument(where + ": " + out.rank.message +
                                " (injury.uncarried is \"refuse\"; \"hold\" makes them trajectory constraints)");
  std::vector<double> carried, held;
  for (std::size_t i = 0; i < set.names.size(); ++i) {
    const bool ok = std::find(out.rank.carried.begin(), out.rank.carried.end(), set.names[i]) != out.rank.carried.end();
    (ok ? out.carried.names : out.held.names).push_back(set.names[i]);
    (ok ? carried : held).push_back(set.targets[static_cast<Eigen::Index>(i)]);
  }
  out.carried.targets = to_vector(carried);
  out.held.targets = to_vector(held);
  return out;
}

mcmotion::PassiveTorques study_passive_torques(const mcmotion::Model& model, const Config& c) {
  std::vector<mcmotion::PassiveCoordinateMoment> moments;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < c.injury.passive_moments.size(); ++i) {
    const std::string& name = c.injury.passive_moments[i];
    const std::string where = "injury.passive_moments[" + std::to_string(i) + "]";
    const std::vector<std::string> coords = joint_coordinates(model, name, where);
    for (const std::string& k : coords) {
      if (!mcmotion::human::has_published_passive_moment(k)) {
        if (coords.size() == 1)
          throw std::invalid_argument(where + ": no published passive moment for '" + k +
                                      "' (docs/injury.md lists the coordinates)");
        continue;  // a group's coordinate without one (the ankle's axial rotation)
      }
      if (!seen.insert(k).second) throw std::invalid_argument(where + ": '" + k + "' is listed twice");
      moments.push_back(mcmotion::human::published_passive_moment(k, c.injury.damping));
    }
  }
  return mcmotion::PassiveTorques(model, moments);
}

void apply_injury(mcmotion::nlp::Phase& phase, const ConstantTorqueSplit& split,
                  const mcmotion::PassiveTorques& passive, const Config& c) {
  if (!passive.empty()) phase.set_passive_torques(passive);
  if (!split.held.names.empty()) phase.hold_torques(split.held.names, split.held.targets, c.injury.held_tolerance);
}

void check_injury(const mcmotion::human::HumanModel& h, const std::vector<mcmotion::Contact>& lift_contacts,
                  const Config& c) {
  static_cast<void>(study_passive_torques(h.model, c));
  for (std::size_t i = 0; i < c.scenarios.size(); ++i) {
    const Scenario& sc = c.scenarios[i];
    const ConstantTorqueSet set = constant_torque_set(h.model, sc, i);
    if (c.injury.uncarried == "refuse" && !set.names.empty())
      static_cast<void>(split_constant_torque(h.model, lift_contacts, set, {h.sitting}, c,
                                              "scenarios[" + std::to_string(i) + "] (" + sc.name + ").passive"));
  }
}

nlohmann::json split_json(const ConstantTorqueSplit& s) {
  return {{"carried", s.carried.names},
          {"held", s.held.names},
          {"omega_rank", s.rank.rank},
          {"omega_rows", s.rank.rows},
          {"omega_condition", s.rank.condition},
          {"message", s.rank.message}};
}

}  // namespace mcmotion::spt
