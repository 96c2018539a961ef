// Prints f and FNV-1a hashes of ∇f, g, J, H and of the structures of the planar example and of SPT scenario
// Sc5 at their initial guesses: compiled against two versions of the headers, equal output means the same
// numbers to the bit (docs/nlp.md, "Phases"). Not built by CMake; with the flags of the project's binaries:
//   g++ -std=c++17 -O3 -march=native -ffp-contract=off -Iinclude -Iapps/spt/include -Itests/support \
//     -I/usr/include/eigen3 -isystem /usr/include/coin tests/tools/problem_fingerprint.cpp \
//     apps/spt/src/config.cpp apps/spt/src/problem.cpp -lipopt -ltinyxml2 -lpthread
//   ./a.out apps/spt/spt_paper.json              (FP_DUMP=prefix also writes the vectors)
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mcmotion/spt/config.hpp>
#include <mcmotion/spt/problem.hpp>
#include <string>
#include "planar_transfer.hpp"

namespace spt = mcmotion::spt;
static unsigned long long fnv(const Eigen::VectorXd& v) {
  unsigned long long h = 1469598103934665603ULL;
  const unsigned char* p = reinterpret_cast<const unsigned char*>(v.data());
  for (std::size_t i = 0; i < sizeof(double) * v.size(); ++i) {
    h ^= p[i];
    h *= 1099511628211ULL;
  }
  return h;
}
template <class P>
void print(const char* name, P& p, const Eigen::VectorXd& x) {
  Eigen::VectorXd g, grad, J, H;
  const double f = p.cost(x);
  p.cost_gradient(x, grad);
  p.constraints(x, g);
  p.constraint_jacobian(x, J);
  Eigen::VectorXd lambda(p.n_constraints());
  for (int i = 0; i < lambda.size(); ++i) lambda[i] = 0.1 * std::sin(i + 1.0);
  p.lagrangian_hessian(x, 0.7, lambda, H);
  std::vector<int> r, c, hr, hc;
  p.jacobian_structure(r, c);
  p.hessian_structure(hr, hc);
  Eigen::VectorXd s(r.size() + c.size() + hr.size() + hc.size());
  int k = 0;
  for (auto* v : {&r, &c, &hr, &hc})
    for (int i : *v) s[k++] = i;
  if (std::getenv("FP_DUMP")) {
    std::string f = std::string(std::getenv("FP_DUMP")) + "_" + name + ".bin";
    FILE* o = std::fopen(f.c_str(), "wb");
    for (auto* v : {&grad, &g, &J, &H}) {
      long n = v->size();
      std::fwrite(&n, sizeof n, 1, o);
      std::fwrite(v->data(), 8, n, o);
    }
    std::fclose(o);
  }
  std::printf(
      "%s: n %d m %d nnzJ %d nnzH %d\n  f %a (%.17g)\n  |grad| %.17g hash %016llx\n  |g| %.17g hash %016llx\n"
      "  |J| %.17g hash %016llx\n  |H| %.17g hash %016llx\n  structure hash %016llx\n",
      name, p.n_variables(), p.n_constraints(), (int)J.size(), (int)H.size(), f, f, grad.norm(), fnv(grad), g.norm(),
      fnv(g), J.norm(), fnv(J), H.norm(), fnv(H), fnv(s));
}
int main(int argc, char** argv) {
  mcmotion::nlp::PaperProblemSettings st;
  Eigen::Vector3d qa, qb;
  auto p = planar::problem(2.0, st, &qa, &qb);
  print("planar", p, planar::initial_guess(p, qa, qb));
  if (argc > 1) {
    spt::Config c = spt::load_config(argv[1]);
    auto sp = spt::build_scenario(c, c.scenarios[4]);
    print(c.scenarios[4].name.c_str(), *sp->problem, spt::initial_guess(*sp, c));
  }
}
