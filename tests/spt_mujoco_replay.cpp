// A study's MuJoCo files replayed by MuJoCo: <folder>/model.xml loads with the seats, handles and floor
// and a site per contact point; every <Sc>_motion.xml loads (it includes model.xml) with one key per
// skeleton row, at the skeleton's times, with the trajectory's q; at every key, MuJoCo's site positions
// and centre of mass are the skeleton CSV's. The folder: environment variable MCMOTION_SPT_OUTPUTS
// (tests/CMakeLists.txt runs a short study into it first).
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct MjDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
  void operator()(mjData* d) const { mj_deleteData(d); }
};

std::string folder() {
  const char* f = std::getenv("MCMOTION_SPT_OUTPUTS");
  return f ? f : "";
}

std::unique_ptr<mjModel, MjDeleter> load(const std::string& path) {
  char error[1000] = "";
  std::unique_ptr<mjModel, MjDeleter> m(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
  EXPECT_TRUE(m) << path << ": " << error;
  return m;
}

using Columns = std::map<std::string, std::vector<double>>;
Columns read_csv(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) header.push_back(h);
  Columns cols;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::size_t k = 0;
    for (std::string v; std::getline(ls, v, ','); ++k) cols[header.at(k)].push_back(std::stod(v));
  }
  return cols;
}

TEST(SptMuJoCoReplay, ModelAndKeyframesReplayTheStudy) {
  const std::string dir = folder();
  ASSERT_FALSE(dir.empty()) << "set MCMOTION_SPT_OUTPUTS to a results folder";
  auto model = load(dir + "/model.xml");
  ASSERT_TRUE(model);
  for (const char* g : {"floor", "initial_seat", "final_seat", "left_handle", "right_handle"})
    EXPECT_GE(mj_name2id(model.get(), mjOBJ_GEOM, g), 0) << g;
  int replayed = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string file = entry.path().filename().string();
    if (file.size() < 11 || file.substr(file.size() - 11) != "_motion.xml") continue;
    const std::string sc = file.substr(0, file.size() - 11);
    SCOPED_TRACE(sc);
    auto m = load(entry.path().string());
    ASSERT_TRUE(m);
    const Columns sk = read_csv(dir + "/" + sc + "_skeleton.csv"), tr = read_csv(dir + "/" + sc + "_trajectory.csv");
    const std::size_t n = sk.at("time").size();
    ASSERT_EQ(m->nkey, static_cast<int>(n));
    ASSERT_EQ(tr.at("time").size(), 2 * (n - 1) + 1);  // the trajectory has twice the skeleton's intervals
    std::unique_ptr<mjData, MjDeleter> d(mj_makeData(m.get()));
    double worst_site = 0, worst_com = 0, worst_q = 0;
    int sites = 0;
    for (std::size_t k = 0; k < n; ++k) {
      EXPECT_NEAR(m->key_time[k], sk.at("time")[k], 1e-8);
      mj_resetDataKeyframe(m.get(), d.get(), static_cast<int>(k));
      for (int j = 0; j < m->njnt; ++j) {
        const std::string name = mj_id2name(m.get(), mjOBJ_JOINT, j);
        worst_q = std::max(worst_q, std::abs(d->qpos[m->jnt_qposadr[j]] - tr.at("q_" + name).at(2 * k)));
      }
      mj_kinematics(m.get(), d.get());
      mj_comPos(m.get(), d.get());
      sites = 0;
      for (int s = 0; s < m->nsite; ++s) {
        const std::string name = mj_id2name(m.get(), mjOBJ_SITE, s);
        if (!sk.count(name + "_x")) continue;
        ++sites;
        for (int a = 0; a < 3; ++a)
          worst_site = std::max(worst_site, std::abs(d->site_xpos[3 * s + a] - sk.at(name + "_" + "xyz"[a])[k]));
      }
      const int root = 1;  // the pelvis: its subtree is the whole body
      for (int a = 0; a < 3; ++a)
        worst_com =
            std::max(worst_com, std::abs(d->subtree_com[3 * root + a] - sk.at(std::string("com_") + "xyz"[a])[k]));
    }
    EXPECT_GE(sites, 16 + 24);  // the contact points and the skeleton's frames
    EXPECT_LT(worst_q, 1e-8) << "key qpos vs trajectory q";
    EXPECT_LT(worst_site, 1e-7) << "MuJoCo site positions vs skeleton CSV (9 digits)";
    EXPECT_LT(worst_com, 1e-7) << "MuJoCo centre of mass vs skeleton CSV";
    std::printf("%s: %zu keys, %d sites, worst |Δq| %.2e, |Δsite| %.2e m, |Δcom| %.2e m\n", sc.c_str(), n, sites,
                worst_q, worst_site, worst_com);
    ++replayed;
  }
  EXPECT_GE(replayed, 1) << "no <Sc>_motion.xml in " << dir;
}

}  // namespace
