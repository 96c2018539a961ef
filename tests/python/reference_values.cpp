// C++ values the Python tests compare the bindings with (tests/python/test_reference.py): dynamics of the
// benchmark humanoid at a fixed state, a force distribution on the human model, a spline evaluation.
//   mcmotion_python_reference human38.urdf out.json
#include <mcmotion/mcmotion.hpp>
#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>

namespace {
using nlohmann::json;
json vec(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
json mat(const Eigen::MatrixXd& m) {  // row-major nested lists
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) rows.push_back(vec(m.row(i).transpose()));
  return rows;
}
/// The fixed state of the tests: q_k = 0.3 sin(k + 1), v_k = cos(2k + 1), a_k = 0.5 sin(3k + 2).
void state(int nv, Eigen::VectorXd& q, Eigen::VectorXd& v, Eigen::VectorXd& a) {
  q.resize(nv), v.resize(nv), a.resize(nv);
  for (int k = 0; k < nv; ++k)
    q[k] = 0.3 * std::sin(k + 1.0), v[k] = std::cos(2.0 * k + 1.0), a[k] = 0.5 * std::sin(3.0 * k + 2.0);
}
}  // namespace

int main(int argc, char** argv) {
  using namespace mcmotion;
  if (argc != 3) {
    std::cerr << "usage: mcmotion_python_reference human38.urdf out.json\n";
    return 2;
  }
  json out;
  {
    const Model model = urdf::load(argv[1]);
    Data data(model);
    Eigen::VectorXd q, v, a;
    state(model.nv(), q, v, a);
    json& d = out["human38"];
    d["q"] = vec(q), d["v"] = vec(v), d["a"] = vec(a);
    const Eigen::VectorXd tau = rnea(model, data, q, v, a);
    d["tau"] = vec(tau);
    d["tau_abs_sum"] = tau.cwiseAbs().sum();
    std::vector<Force> fext(model.nbodies(), Force::Zero());
    for (int b = 1; b < model.nbodies(); ++b)
      fext[b] = Force(Eigen::Vector3d(b, -0.5 * b, 2.0), Eigen::Vector3d(0.1, 0.2, -0.3 * b));
    d["tau_fext"] = vec(rnea(model, data, q, v, a, fext));
    d["M"] = mat(crba(model, data, q));
    d["nle"] = vec(nonlinear_effects(model, data, q, v));
    d["g"] = vec(compute_generalized_gravity(model, data, q));
    RneaDerivatives rd(model);
    compute_rnea_derivatives(model, data, q, v, a, rd);
    d["dtau_dq"] = mat(rd.dtau_dq);
    d["dtau_dv"] = mat(rd.dtau_dv);
    const std::string frame = model.frame(model.nframes() - 1).name;
    d["frame"] = frame;
    Eigen::MatrixXd J(6, model.nv());
    compute_frame_jacobian(model, data, q, model.frame_id(frame), ReferenceFrame::LocalWorldAligned, J);
    d["frame_jacobian_lwa"] = mat(J);
    forward_kinematics(model, data, q, v, a);
    const SE3 oMf = frame_placement(model, data, model.frame_id(frame));
    d["frame_rotation"] = mat(oMf.rotation);
    d["frame_translation"] = vec(oMf.translation);
    d["frame_velocity_local"] = vec(frame_velocity(model, data, model.frame_id(frame)).toVector());
    d["frame_classical_acceleration"] =
        vec(frame_classical_acceleration(model, data, model.frame_id(frame)).toVector());
    d["com"] = vec(center_of_mass(model, data, q));
    d["Jcom"] = mat(jacobian_center_of_mass(model, data, q));
  }
  {
    // The SPT's contact set on a 75 kg, 1.75 m subject: four sole and four palm corners, knees at -30 N m.
    const human::HumanModel h = human::build_model(human::Subject{}, human::BuildOptions{true});
    const Model& model = h.model;
    std::vector<Contact> contacts;
    for (const char* side : {"l_", "r_"}) {
      contacts.push_back(make_contact(model, std::string(side) + "foot", std::string(side) + "sole",
                                      human::sole_corners(h, side, 0.8, 1.0)));
      contacts.push_back(make_contact(model, std::string(side) + "hand", std::string(side) + "palm",
                                      human::palm_corners(h, side, 1.0, 1.0)));
    }
    const ForceDistribution fd(model, contacts, {"l_knee", "r_knee"});
    ForceDistributionData r(fd);
    Data data(model);
    Eigen::VectorXd q, v, a;
    state(model.nv(), q, v, a);
    q = h.sitting + 0.1 * q;
    const Eigen::VectorXd beta = Eigen::Vector4d(1.0, 2.0, 0.5, 1.5), targets = Eigen::Vector2d(-30.0, -30.0);
    fd.compute(model, data, q, v, a, beta, targets, r);
    json& d = out["distribution"];
    d["q"] = vec(q), d["v"] = vec(v), d["a"] = vec(a), d["beta"] = vec(beta), d["targets"] = vec(targets);
    d["ok"] = r.ok;
    d["tau"] = vec(r.tau);
    Eigen::MatrixXd F(fd.n_points(), 3);
    for (int i = 0; i < fd.n_points(); ++i) F.row(i) = r.forces[i].transpose();
    d["forces"] = mat(F);
    d["multipliers"] = vec(r.lambda);
  }
  {
    const KnotVector k = KnotVector::clamped_uniform(5, 9);
    Eigen::MatrixXd P(3, 9);
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 9; ++i) P(j, i) = std::sin(1.0 + j + 0.7 * i);
    const SplineTrajectory s(k, P, 1.3);
    Eigen::MatrixXd out4(3, 4);
    s.evaluate(0.41, 3, out4);
    json& d = out["spline"];
    d["control_points"] = mat(P), d["duration"] = 1.3, d["t"] = 0.41, d["evaluate"] = mat(out4);
  }
  std::ofstream(argv[2]) << out.dump();
  return 0;
}
