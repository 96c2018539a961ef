// Loads the humanoid model and prints its inverse dynamics for a random state.
//   mcmotion_inverse_dynamics [model.urdf] [seed]
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <mcmotion/mcmotion.hpp>
#include <random>

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : MCMOTION_DEFAULT_MODEL;
  const unsigned seed = argc > 2 ? static_cast<unsigned>(std::strtoul(argv[2], nullptr, 10)) : 1u;
  try {
    const mcmotion::Model model = mcmotion::urdf::load(path);
    mcmotion::Data data(model);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Eigen::VectorXd q(model.nv()), v(model.nv()), a(model.nv());
    for (int k = 0; k < model.nv(); ++k) {
      q[k] = 0.5 * u(rng);
      v[k] = u(rng);
      a[k] = u(rng);
    }
    const Eigen::VectorXd tau = mcmotion::rnea(model, data, q, v, a);
    const Eigen::VectorXd check = mcmotion::crba(model, data, q) * a + mcmotion::nonlinear_effects(model, data, q, v);
    std::cout << "model '" << model.name << "': nv = " << model.nv() << ", bodies = " << model.nbodies() - 1
              << ", mass = " << model.total_mass() << " kg\n"
              << "inverse dynamics tau = M(q) a + C(q, v) + G(q) for a random state (seed " << seed << "):\n";
    std::cout << std::left << std::setw(16) << "coordinate" << std::right << std::setw(12) << "q" << std::setw(12)
              << "v" << std::setw(12) << "a" << std::setw(14) << "tau"
              << "\n";
    std::cout << std::fixed << std::setprecision(4);
    for (int k = 0; k < model.nv(); ++k)
      std::cout << std::left << std::setw(16) << model.coordinate_name(k) << std::right << std::setw(12) << q[k]
                << std::setw(12) << v[k] << std::setw(12) << a[k] << std::setw(14) << tau[k] << "\n";
    std::cout << std::scientific << std::setprecision(2) << "check: |rnea - (crba a + nle)| = " << (tau - check).norm()
              << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
