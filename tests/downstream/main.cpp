// A user's program: loads a URDF and checks RNEA against CRBA + nonlinear effects.
#include <iostream>
#include <mcmotion/mcmotion.hpp>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const mcmotion::Model model = mcmotion::urdf::load(argv[1]);
  mcmotion::Data data(model);
  const Eigen::VectorXd q = Eigen::VectorXd::Random(model.nv()), v = Eigen::VectorXd::Random(model.nv()),
                        a = Eigen::VectorXd::Random(model.nv());
  const Eigen::VectorXd tau = mcmotion::rnea(model, data, q, v, a);
  const Eigen::VectorXd nle = mcmotion::nonlinear_effects(model, data, q, v);
  const double err = (tau - mcmotion::crba(model, data, q) * a - nle).norm();
  std::cout << "nv = " << model.nv() << ", |rnea - (M a + nle)| = " << err << "\n";
  return err < 1e-9 ? 0 : 1;
}
