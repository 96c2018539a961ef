// The definitions of <mcmotion/spt/scene.hpp> (the SPT study's library; the contracts are in the header).
#include <mcmotion/spt/scene.hpp>

#include <mcmotion/spt/transfer.hpp>

namespace mcmotion::spt {

std::vector<mcmotion::mjcf::Geom> environment_geoms(const Config& c) {
  using mcmotion::SE3;
  std::vector<mcmotion::mjcf::Geom> g;
  g.push_back(
      {"floor", "plane", SE3::Identity(), Eigen::Vector3d(1.5, 1.5, 0.05), Eigen::Vector4d(0.85, 0.85, 0.8, 1)});
  for (const auto& [name, p] :
       {std::pair<std::string, Placement>{"initial_seat", c.initial_back}, {"final_seat", c.final_back}}) {
    const double front = 0.12, back = c.seat_depth + 0.1, thick = 0.04;
    const Eigen::Vector3d centre(p.position.x() + 0.5 * (front - back), p.position.y(), p.position.z() - 0.5 * thick);
    g.push_back({name, "box", SE3(Eigen::Matrix3d::Identity(), centre),
                 Eigen::Vector3d(0.5 * (front + back), 0.18, 0.5 * thick), Eigen::Vector4d(0.45, 0.5, 0.6, 1)});
  }
  const double r = 0.015;
  for (const auto& [name, p] :
       {std::pair<std::string, Placement>{"right_handle", c.right_hand}, {"left_handle", c.left_hand}}) {
    const SE3 target = placement_se3(p);
    // Cylinder axis (MuJoCo: local z) along the target's y axis, just under the palm surface.
    const Eigen::Matrix3d R =
        target.rotation * mcmotion::rotation_about_axis(Eigen::Vector3d(Eigen::Vector3d::UnitX()), -0.5 * M_PI);
    g.push_back({name, "cylinder", SE3(R, target.translation - Eigen::Vector3d(0, 0, r)), Eigen::Vector3d(r, 0.1, 0),
                 Eigen::Vector4d(0.3, 0.3, 0.3, 1)});
  }
  return g;
}

mcmotion::mjcf::Options mjcf_options(const mcmotion::ForceDistribution& fd, const Config& c) {
  mcmotion::mjcf::Options o;
  o.world_geoms = environment_geoms(c);
  for (int i = 0; i < fd.n_points(); ++i)
    o.sites.push_back({point_name(fd, i), fd.contacts()[fd.point_contact(i)].frame,
                       mcmotion::SE3(Eigen::Matrix3d::Identity(), point_offset(fd, i)), 0.008,
                       Eigen::Vector4d(0.9, 0.2, 0.1, 1)});
  return o;
}

std::string scene_mjcf(const mcmotion::human::HumanModel& human, const mcmotion::ForceDistribution& fd,
                       const Config& c) {
  return mcmotion::mjcf::to_string(human.model, mjcf_options(fd, c));
}

std::string motion_keyframes(const ScenarioProblem& sp, const Eigen::VectorXd& x, int n) {
  const Eigen::VectorXd s = Eigen::VectorXd::LinSpaced(n + 1, 0.0, 1.0);
  const SampledMotion m = sample_motion(sp, x, s);
  return mcmotion::mjcf::keyframes_to_string("model.xml", m.time, m.q, &m.v);
}

const std::vector<std::string>& skeleton_frames() {
  static const std::vector<std::string> f = [] {
    std::vector<std::string> out = {"seat", "head_top"};
    for (const char* side : {"l_", "r_"})
      for (const char* n :
           {"shoulder_center", "elbow_center", "wrist_center", "palm", "hip_center", "knee_center", "ankle_center",
            "sole_heel_lateral", "sole_heel_medial", "sole_toe_medial", "sole_toe_lateral"})
        out.push_back(std::string(side) + n);
    return out;
  }();
  return f;
}

std::string skeleton_table(const mcmotion::Model& m, const mcmotion::ForceDistribution& fd, double duration, int n,
                           const std::function<Eigen::VectorXd(double)>& q_at,
                           const std::function<int(double)>& phase_at) {
  using namespace mcmotion;
  if (n < 1) throw std::invalid_argument("skeleton_table: n must be at least 1");
  std::ostringstream os;
  os << std::setprecision(9) << "time,percent" << (phase_at ? ",phase" : "")
     << ",pelvis_x,pelvis_y,pelvis_z,torso_x,torso_y,torso_z";
  for (const auto& f : skeleton_frames()) os << ',' << f << "_x," << f << "_y," << f << "_z";
  os << ",com_x,com_y,com_z";
  for (int i = 0; i < fd.n_points(); ++i) {
    const std::string p = point_name(fd, i);
    os << ',' << p << "_x," << p << "_y," << p << "_z";
  }
  for (const auto& c : fd.contacts())
    os << ',' << c.name << "_normal_x," << c.name << "_normal_y," << c.name << "_normal_z";
  os << '\n';
  Data d(m);
  const int torso = m.body_id("torso");
  for (int i = 0; i <= n; ++i) {
    const double s = double(i) / n;
    const Eigen::VectorXd q = q_at(s);
    center_of_mass(m, d, q);  // also the placements
    update_frame_placements(m, d);
    const auto put = [&](const Eigen::Vector3d& p) { os << ',' << p.x() << ',' << p.y() << ',' << p.z(); };
    os << s * duration << ',' << 100 * s;
    if (phase_at) os << ',' << phase_at(s);
    put(d.oMi[1].translation);
    put(d.oMi[torso].translation);
    for (const auto& f : skeleton_frames()) put(d.oMf[m.frame_id(f)].translation);
    put(d.com);
    for (int j = 0; j < fd.n_points(); ++j)
      put(d.oMf[fd.contacts()[fd.point_contact(j)].frame].act(point_offset(fd, j)));
    for (const auto& c : fd.contacts()) put(d.oMf[c.frame].rotation.col(2));
    os << '\n';
  }
  return os.str();
}

std::string skeleton_csv(const ScenarioProblem& sp, const Eigen::VectorXd& x, int n) {
  const mcmotion::SplineTrajectory tr = sp.problem->trajectory(x);
  Eigen::MatrixXd out(sp.human.model.nv(), 1);
  return skeleton_table(sp.human.model, sp.problem->distribution(), tr.duration(), n, [&](double s) {
    tr.evaluate_normalized(s, 0, out);
    return Eigen::VectorXd(out.col(0));
  });
}

nlohmann::json viewer_scene_json(const mcmotion::human::HumanModel& human, const mcmotion::ForceDistribution& fd,
                                 const Config& c) {
  using namespace mcmotion;
  const Model& m = human.model;
  Data d(m);
  forward_kinematics(m, d, Eigen::VectorXd::Zero(m.nv()));
  update_frame_placements(m, d);
  std::map<std::string, std::vector<std::string>> derived = {{"neck", {"l_shoulder_center", "r_shoulder_center"}}};
  for (const std::string s : {"l_", "r_"}) {
    derived[s + "heel"] = {s + "sole_heel_lateral", s + "sole_heel_medial"};
    derived[s + "toe"] = {s + "sole_toe_lateral", s + "sole_toe_medial"};
  }
  const std::function<Eigen::Vector3d(const std::string&)> at = [&](const std::string& landmark) -> Eigen::Vector3d {
    if (landmark == "pelvis" || landmark == "torso") return d.oMi[m.body_id(landmark)].translation;
    if (derived.count(landmark)) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (const auto& p : derived.at(landmark)) sum += at(p);
      return sum / static_cast<double>(derived.at(landmark).size());
    }
    return d.oMf[m.frame_id(landmark)].translation;
  };
  nlohmann::json segments = nlohmann::json::array();
  const auto segment = [&](const std::string& from, const std::string& to, double mass, int share = 1) {
    const double L = (at(from) - at(to)).norm();
    const double r = std::clamp(std::sqrt(mass / share / (1000.0 * M_PI * std::max(L, 0.05))), 0.02, 0.13);
    segments.push_back({{"from", from}, {"to", to}, {"radius", r}});
  };
  const auto mass = [&](const std::string& body) { return m.inertia(m.body_id(body)).mass; };
  segment("pelvis", "torso", mass("pelvis"), 2);
  segment("l_hip_center", "r_hip_center", mass("pelvis"), 2);
  const double head = human.mass[human::kHead];  // the torso body holds a locked head's mass
  segment("torso", "neck", mass("torso") - (m.has_body("head") ? 0.0 : head));
  segment("neck", "head_top", head);
  for (const std::string s : {"l_", "r_"}) {
    segment("neck", s + "shoulder_center", 0.5, 1);  // the shoulder girdle: a thin bar
    segment(s + "shoulder_center", s + "elbow_center", mass(s + "upper_arm"));
    segment(s + "elbow_center", s + "wrist_center", mass(s + "forearm"));
    segment(s + "wrist_center", s + "palm", mass(s + "hand"));
    segment(s + "hip_center", s + "knee_center", mass(s + "thigh"));
    segment(s + "knee_center", s + "ankle_center", mass(s + "shank"));
    segment(s + "heel", s + "toe", mass(s + "foot"));
    segment(s + "ankle_center", s + "heel", 0.2);
  }
  static const std::map<std::string, std::string> colours = {
      {"left_hand", "#d62728"},    {"right_hand", "#1f77b4"}, {"left_foot", "#ff9896"},
      {"right_foot", "#aec7e8"},   {"initial_seat", "#2ca02c"}, {"final_seat", "#9467bd"}};
  nlohmann::json contacts = nlohmann::json::array();
  for (int k = 0; k < fd.n_contacts(); ++k) {
    nlohmann::json points = nlohmann::json::array();
    for (int i = fd.contact_first_point(k);
         i < fd.contact_first_point(k) + static_cast<int>(fd.contacts()[k].points.size()); ++i)
      points.push_back(point_name(fd, i));
    const auto& n = fd.contacts()[k].name;
    const std::string group = seat_of_contact(n);  // a seat's patches are one seat on the timeline
    const std::string key = group.empty() ? n : group;
    nlohmann::json entry = {{"name", n},
                            {"points", points},
                            {"color", colours.count(key) ? colours.at(key) : "#777777"},
                            {"mu", fd.contacts()[k].points.front().mu}};
    if (!group.empty()) entry["group"] = group;
    contacts.push_back(entry);
  }
  nlohmann::json env = nlohmann::json::array();
  for (const auto& g : environment_geoms(c)) {
    const Eigen::Quaterniond q(g.pose.rotation);
    char rgb[8];
    std::snprintf(rgb, sizeof rgb, "#%02x%02x%02x", int(255 * g.rgba[0]), int(255 * g.rgba[1]), int(255 * g.rgba[2]));
    env.push_back({{"name", g.name},
                   {"type", g.type},
                   {"position", {g.pose.translation.x(), g.pose.translation.y(), g.pose.translation.z()}},
                   {"quaternion", {q.w(), q.x(), q.y(), q.z()}},
                   {"size", {g.size.x(), g.size.y(), g.size.z()}},
                   {"color", rgb}});
  }
  return {{"format", "mcmotion viewer scene 1"},
          {"landmarks", skeleton_frames()},
          {"derived", derived},
          {"segments", segments},
          {"contacts", contacts},
          {"environment", env},
          {"body_weight", m.weight()},
          {"axes", "x forward, y left, z up (m)"}};
}

}  // namespace mcmotion::spt
