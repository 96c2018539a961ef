// Our MJCF export read by MuJoCo (Debian libmujoco-dev), an independent multibody engine: for every
// model, MuJoCo's joints are our coordinates in order, its masses ours, its site placements our frame
// placements, its inverse dynamics (mj_inverse, with the external or contact forces mapped by mj_applyFT)
// our RNEA, and its forward dynamics (mj_forward with our torques as qfrc_applied and the forces as
// xfrc_applied) gives back our accelerations. On the SPT subject, at states of the Sc5 solution with the
// study's contact forces (knees at −30 N·m), MuJoCo's torques are the study's, and its forward dynamics
// under those torques and contact forces (xfrc_applied) gives the trajectory's accelerations.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <filesystem>
#include <fstream>
#include <mcmotion/mcmotion.hpp>
#include <mcmotion/multibody/mjcf.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>

#include <mcmotion/spt/scene.hpp>

namespace spt = mcmotion::spt;

namespace {
using mcmotion::Model;

struct MjDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDeleter>;

std::filesystem::path scratch_dir() {
  const auto dir = std::filesystem::temp_directory_path() / ("mcmotion_mjcf_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

MjModelPtr load_mjcf(const std::string& path) {
  char error[1000] = "";
  MjModelPtr m(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
  EXPECT_TRUE(m) << path << ": " << error;
  return m;
}

MjModelPtr load_text(const std::string& xml, const std::string& file) {
  const std::string path = (scratch_dir() / file).string();
  std::ofstream(path) << xml;
  return load_mjcf(path);
}

std::string mj_name(const mjModel* m, int adr) { return std::string(m->names + adr); }

/// Generalized force of world forces f_k at world points p_k on bodies b_k, as MuJoCo maps them.
Eigen::VectorXd mj_generalized(const mjModel* m, mjData* d, const std::vector<Eigen::Vector3d>& f,
                               const std::vector<Eigen::Vector3d>& torque, const std::vector<Eigen::Vector3d>& p,
                               const std::vector<int>& body) {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(m->nv);
  for (std::size_t k = 0; k < f.size(); ++k)
    mj_applyFT(m, d, f[k].data(), torque[k].data(), p[k].data(), body[k], g.data());
  return g;
}

void set_state(const mjModel* m, mjData* d, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
               const Eigen::VectorXd& a) {
  Eigen::Map<Eigen::VectorXd>(d->qpos, m->nq) = q;
  Eigen::Map<Eigen::VectorXd>(d->qvel, m->nv) = v;
  Eigen::Map<Eigen::VectorXd>(d->qacc, m->nv) = a;
}

/// The structure: one MuJoCo joint per coordinate, same names and order; bodies, masses, inertias.
void expect_same_structure(const Model& model, const mjModel* m) {
  ASSERT_EQ(m->nq, model.nv());
  ASSERT_EQ(m->nv, model.nv());
  ASSERT_EQ(m->njnt, model.nv());
  for (int k = 0; k < model.nv(); ++k) {
    EXPECT_EQ(mj_name(m, m->name_jntadr[k]), model.coordinate_name(k));
    EXPECT_EQ(m->jnt_qposadr[k], k);
  }
  double total = 0;
  for (int b = 1; b < m->nbody; ++b) {
    const int ours = model.body_id(mj_name(m, m->name_bodyadr[b]));
    const double mass = model.inertia(ours).mass;
    EXPECT_NEAR(m->body_mass[b], std::max(mass, 1e-9), 1e-14 * (1 + mass));  // Options::min_mass
    total += m->body_mass[b];
  }
  // Bodies missing from MuJoCo's were merged into their child: massless, child at their origin.
  int merged = 0;
  for (int b = 1; b < model.nbodies(); ++b) {
    if (mj_name2id(m, mjOBJ_BODY, model.body_name(b).c_str()) >= 0) continue;
    ++merged;
    EXPECT_EQ(model.inertia(b).mass, 0.0) << model.body_name(b);
    ASSERT_EQ(model.children(b).size(), 1u) << model.body_name(b);
  }
  EXPECT_EQ(m->nbody + merged, model.nbodies());
  EXPECT_NEAR(total, model.total_mass(), 1e-12 * model.total_mass() + 1e-9 * m->nbody);
}

/// Site placements = our frame placements (at the state already in d, after mj_kinematics).
void expect_sites_at_frames(const Model& model, mcmotion::Data& data, const mjModel* m, const mjData* d) {
  int checked = 0;
  for (int s = 0; s < m->nsite; ++s) {
    const std::string n = mj_name(m, m->name_siteadr[s]);
    if (!model.has_frame(n)) continue;
    const mcmotion::SE3& oMf = data.oMf[model.frame_id(n)];
    const Eigen::Map<const Eigen::Vector3d> p(d->site_xpos + 3 * s);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->site_xmat + 9 * s);
    EXPECT_LT((p - oMf.translation).norm(), 1e-12) << n;
    EXPECT_LT((Eigen::Matrix3d(R) - oMf.rotation).norm(), 1e-12) << n;
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(std::count_if(model.frames().begin(), model.frames().end(), [](const auto& f) {
              return f.type != mcmotion::FrameType::Body;
            })));
}

template <typename F>
void expect_invalid(F f, const std::string& message) {
  try {
    f();
    ADD_FAILURE() << "no error; expected: " << message;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
  }
}

struct Named {
  std::string what;
  Model model;
};

std::vector<Named> models() {
  namespace sm = mcmotion::sample_models;
  return {{"double_pendulum", sm::double_pendulum(1.2, 0.8, 0.9, 0.6)},
          {"free_body", sm::free_body(2.0, Eigen::Vector3d(0.1, -0.2, 0.3))},
          {"all_joints_tree", sm::all_joints_tree(5, 4)},
          {"all_joints_tree_deep", sm::all_joints_tree(11, 8)},
          {"human38", mcmotion::urdf::load(std::string(MCMOTION_TEST_DATA_DIR) + "/human38.urdf")},
          {"spt", spt::build_human(spt::Config{}).model}};
}

TEST(MjcfMuJoCo, InverseAndForwardDynamicsEqualOurs) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const auto& [what, model] : models()) {
    SCOPED_TRACE(what);
    MjModelPtr m = load_text(mcmotion::mjcf::to_string(model), what + ".xml");
    ASSERT_TRUE(m);
    expect_same_structure(model, m.get());
    m->opt.disableflags |= mjDSBL_CONSTRAINT;  // no joint-limit forces: the comparison is of the dynamics
    MjDataPtr d(mj_makeData(m.get()));
    mcmotion::Data data(model);
    for (int trial = 0; trial < 5; ++trial) {
      Eigen::VectorXd q(model.nv()), v(model.nv()), a(model.nv());
      for (int k = 0; k < model.nv(); ++k) q[k] = u(rng), v[k] = 2 * u(rng), a[k] = 3 * u(rng);
      // External forces on every body, in its frame at its origin (rnea's convention).
      std::vector<mcmotion::Force> fext(model.nbodies(), mcmotion::Force::Zero());
      for (int b = 1; b < model.nbodies(); ++b)  // not on a body merged into its child (it has no MuJoCo body)
        if (mj_name2id(m.get(), mjOBJ_BODY, model.body_name(b).c_str()) >= 0)
          fext[b] = mcmotion::Force(Eigen::Vector3d(u(rng), u(rng), u(rng)) * 20,
                                    Eigen::Vector3d(u(rng), u(rng), u(rng)) * 5);
      const Eigen::VectorXd tau = mcmotion::rnea(model, data, q, v, a, fext);
      mcmotion::forward_kinematics(model, data, q);
      mcmotion::update_frame_placements(model, data);

      set_state(m.get(), d.get(), q, v, a);
      mj_inverse(m.get(), d.get());
      expect_sites_at_frames(model, data, m.get(), d.get());
      std::vector<Eigen::Vector3d> f, n, p;
      std::vector<int> body;
      for (int b = 1; b < m->nbody; ++b) {
        const int ours = model.body_id(mj_name(m.get(), m->name_bodyadr[b]));
        const Eigen::Map<const Eigen::Vector3d> xpos(d->xpos + 3 * b);
        EXPECT_LT((xpos - data.oMi[ours].translation).norm(), 1e-12);
        const Eigen::Matrix3d& R = data.oMi[ours].rotation;
        f.push_back(R * fext[ours].linear), n.push_back(R * fext[ours].angular), p.push_back(xpos), body.push_back(b);
      }
      const Eigen::VectorXd g = mj_generalized(m.get(), d.get(), f, n, p, body);
      const Eigen::VectorXd tau_mj = Eigen::Map<const Eigen::VectorXd>(d->qfrc_inverse, m->nv) - g;
      EXPECT_LT((tau_mj - tau).norm(), 1e-11 * (1 + tau.norm())) << "trial " << trial;

      // Forward: our torques and the same forces as xfrc_applied (a wrench at the body's centre of mass).
      Eigen::Map<Eigen::VectorXd>(d->qfrc_applied, m->nv) = tau;
      for (int b = 1; b < m->nbody; ++b) {
        const Eigen::Map<const Eigen::Vector3d> xipos(d->xipos + 3 * b);
        const Eigen::Vector3d torque_com = n[b - 1] + (p[b - 1] - xipos).cross(f[b - 1]);
        for (int k = 0; k < 3; ++k)
          d->xfrc_applied[6 * b + k] = f[b - 1][k], d->xfrc_applied[6 * b + 3 + k] = torque_com[k];
      }
      mj_forward(m.get(), d.get());
      const Eigen::VectorXd qacc = Eigen::Map<const Eigen::VectorXd>(d->qacc, m->nv);
      EXPECT_LT((qacc - a).norm(), 1e-10 * (1 + a.norm())) << "trial " << trial;
      mju_zero(d->xfrc_applied, 6 * m->nbody);
      mju_zero(d->qfrc_applied, m->nv);
    }
  }
}

TEST(MjcfMuJoCo, SptContactForcesGiveTheStudysTorques) {
  const nlohmann::json j =
      nlohmann::json::parse(std::ifstream(std::string(MCMOTION_TEST_DATA_DIR) + "/spt_sc5_states.json"));
  const spt::Config cfg;  // the paper's study (apps/spt/spt_paper.json's subject and contacts)
  const auto human = spt::build_human(cfg);
  const Model& model = human.model;
  const auto contacts = spt::build_contacts(human, cfg);
  const mcmotion::ForceDistribution fd(model, contacts, {"l_knee", "r_knee"});
  const auto names = j.at("coordinates").get<std::vector<std::string>>();
  ASSERT_EQ(static_cast<int>(names.size()), model.nv());
  for (int k = 0; k < model.nv(); ++k) ASSERT_EQ(names[k], model.coordinate_name(k));

  // The study's model.xml options: contact points as sites (MuJoCo places them itself), floor, seats, handles.
  const mcmotion::mjcf::Options opt = spt::mjcf_options(fd, cfg);
  MjModelPtr m = load_text(mcmotion::mjcf::to_string(model, opt), "spt_contacts.xml");
  ASSERT_TRUE(m);
  m->opt.disableflags |= mjDSBL_CONSTRAINT;
  MjDataPtr d(mj_makeData(m.get()));
  mcmotion::Data data(model);
  mcmotion::ForceDistribution::Data fdd(fd);
  const auto beta_v = j.at("beta").get<std::vector<double>>();
  const Eigen::VectorXd beta = Eigen::Map<const Eigen::VectorXd>(beta_v.data(), beta_v.size());
  const double knee = j.at("knee_torque").get<double>();
  const Eigen::VectorXd targets = Eigen::VectorXd::Constant(2, -knee);
  const auto rows = [&](const char* key, std::size_t i) {
    const auto r = j.at(key).at(i).get<std::vector<double>>();
    return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(r.data(), r.size()));
  };
  ASSERT_EQ(j.at("q").size(), 11u);
  for (std::size_t i = 0; i < j.at("q").size(); ++i) {
    SCOPED_TRACE("sample " + std::to_string(i));
    const Eigen::VectorXd q = rows("q", i), v = rows("v", i), a = rows("a", i);
    ASSERT_TRUE(fd.compute(model, data, q, v, a, beta, targets, fdd)) << fdd.message;
    // The state is the study's: its torques are those of the trajectory file (10 digits).
    EXPECT_LT((fdd.tau - rows("tau", i)).cwiseAbs().maxCoeff(), 2e-6 * (1 + fdd.tau.cwiseAbs().maxCoeff()));
    EXPECT_NEAR(fdd.tau[model.idx_v("l_knee")], -knee, 1e-8);

    set_state(m.get(), d.get(), q, v, a);
    mj_inverse(m.get(), d.get());
    std::vector<Eigen::Vector3d> f, n, p;
    std::vector<int> body;
    for (int k = 0; k < fd.n_points(); ++k) {
      const int s = mj_name2id(m.get(), mjOBJ_SITE, spt::point_name(fd, k).c_str());
      ASSERT_GE(s, 0);
      const Eigen::Map<const Eigen::Vector3d> site(d->site_xpos + 3 * s);
      EXPECT_LT((site - fdd.positions[k]).norm(), 1e-12);
      f.push_back(fdd.world_forces[k]), n.push_back(Eigen::Vector3d::Zero()), p.push_back(site);
      body.push_back(m->site_bodyid[s]);
    }
    const Eigen::VectorXd tau_mj =
        Eigen::Map<const Eigen::VectorXd>(d->qfrc_inverse, m->nv) - mj_generalized(m.get(), d.get(), f, n, p, body);
    EXPECT_LT((tau_mj - fdd.tau).cwiseAbs().maxCoeff(), 1e-11 * (1 + fdd.tau.cwiseAbs().maxCoeff()));
    EXPECT_LT(tau_mj.head(6).cwiseAbs().maxCoeff(), 1e-8);  // the floating base is balanced
    EXPECT_NEAR(tau_mj[model.idx_v("r_knee")], -knee, 1e-8);

    // Forward: the study's torques as qfrc_applied and its contact forces as xfrc_applied (each body's
    // point forces summed into one wrench at its centre of mass) give back the trajectory's accelerations.
    Eigen::Map<Eigen::VectorXd>(d->qfrc_applied, m->nv) = fdd.tau;
    mju_zero(d->xfrc_applied, 6 * m->nbody);
    for (std::size_t k = 0; k < f.size(); ++k) {
      const int b = body[k];
      const Eigen::Map<const Eigen::Vector3d> xipos(d->xipos + 3 * b);
      const Eigen::Vector3d moment = (p[k] - xipos).cross(f[k]);
      for (int a = 0; a < 3; ++a) d->xfrc_applied[6 * b + a] += f[k][a], d->xfrc_applied[6 * b + 3 + a] += moment[a];
    }
    mj_forward(m.get(), d.get());
    const Eigen::VectorXd qacc = Eigen::Map<const Eigen::VectorXd>(d->qacc, m->nv);
    EXPECT_LT((qacc - a).cwiseAbs().maxCoeff(), 1e-9 * (1 + a.cwiseAbs().maxCoeff()));
    mju_zero(d->qfrc_applied, m->nv);
    mju_zero(d->xfrc_applied, 6 * m->nbody);
  }
}

TEST(MjcfMuJoCo, KeyframesReplayTheMotionThroughTheIncludedModel) {
  const Model model = mcmotion::sample_models::all_joints_tree(5, 4);
  const auto dir = scratch_dir();
  mcmotion::mjcf::save(model, (dir / "model.xml").string());
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(4, 0.0, 0.3);
  Eigen::MatrixXd Q = Eigen::MatrixXd::Random(4, model.nv()), V = Eigen::MatrixXd::Random(4, model.nv());
  std::ofstream(dir / "motion.xml") << mcmotion::mjcf::keyframes_to_string("model.xml", t, Q, &V);
  MjModelPtr m = load_mjcf((dir / "motion.xml").string());
  ASSERT_TRUE(m);
  ASSERT_EQ(m->nkey, 4);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(m->key_time[k], t[k]);
    for (int i = 0; i < model.nv(); ++i) {
      EXPECT_EQ(m->key_qpos[k * m->nq + i], Q(k, i));  // 17 digits: the same doubles
      EXPECT_EQ(m->key_qvel[k * m->nv + i], V(k, i));
    }
  }
}

TEST(MjcfMuJoCo, LimitsMotorsAndBadInput) {
  const Model model = spt::build_human(spt::Config{}).model;
  MjModelPtr m = load_text(mcmotion::mjcf::to_string(model), "limits.xml");
  ASSERT_TRUE(m);
  for (int k = 0; k < model.nv(); ++k) {
    const double lo = model.lower_position_limit()[k], up = model.upper_position_limit()[k];
    EXPECT_EQ(m->jnt_limited[k] != 0, std::isfinite(lo) && std::isfinite(up)) << model.coordinate_name(k);
    if (m->jnt_limited[k]) {
      EXPECT_EQ(m->jnt_range[2 * k], lo);
      EXPECT_EQ(m->jnt_range[2 * k + 1], up);
    }
    EXPECT_EQ(m->dof_armature[k], 0.0);
    EXPECT_EQ(m->dof_damping[k], 0.0);
  }
  EXPECT_EQ(m->nu, model.nv() - 6);  // a motor per coordinate but the floating base's
  for (int u = 0; u < m->nu; ++u) {
    const int k = m->actuator_trnid[2 * u];
    if (std::isfinite(model.effort_limit()[k])) {
      EXPECT_EQ(m->actuator_ctrlrange[2 * u + 1], model.effort_limit()[k]);
    }
  }
  // Names MuJoCo would refuse or that would break the file are errors naming the problem.
  mcmotion::mjcf::Options bad;
  bad.sites.push_back({"l_palm", 0});  // a frame's site already has this name
  expect_invalid([&] { mcmotion::mjcf::to_string(model, bad); }, "the site name 'l_palm' is used twice");
  bad.sites = {{"tip", 10000}};
  EXPECT_THROW(mcmotion::mjcf::to_string(model, bad), std::invalid_argument);
  bad.sites.clear();
  bad.world_geoms.push_back({"floor", "mesh"});
  EXPECT_THROW(mcmotion::mjcf::to_string(model, bad), std::invalid_argument);
  bad.world_geoms = {{"floor", "plane", mcmotion::SE3::Identity(), Eigen::Vector3d(NAN, 1, 1)}};
  EXPECT_THROW(mcmotion::mjcf::to_string(model, bad), std::invalid_argument);
  EXPECT_THROW(mcmotion::mjcf::save(model, "/proc/no/such/folder/model.xml"), std::runtime_error);
  Eigen::MatrixXd Q(2, 3);
  Q.setZero();
  Q(1, 1) = NAN;
  EXPECT_THROW(mcmotion::mjcf::keyframes_to_string("m.xml", Eigen::VectorXd::Zero(2), Q), std::invalid_argument);
  EXPECT_THROW(mcmotion::mjcf::keyframes_to_string("m.xml", Eigen::VectorXd::Zero(3), Eigen::MatrixXd::Zero(2, 3)),
               std::invalid_argument);
  // An escaped model name survives (MuJoCo reads it back).
  Model named = mcmotion::sample_models::double_pendulum();
  named.name = "a<b & \"c\"";
  MjModelPtr mn = load_text(mcmotion::mjcf::to_string(named), "named.xml");
  ASSERT_TRUE(mn);
  EXPECT_EQ(mj_name(mn.get(), 0), named.name);
}

}  // namespace
