#pragma once
// Ipopt's derivative checker on any nlp::Problem at x itself: its log as text (the phase and parameter tests).
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <mcmotion/nlp/ipopt_solver.hpp>
#include <sstream>
#include <string>

#include <unistd.h>

namespace mcmotion::test {

/// \param order "first-order" or "second-order"; \param tol Ipopt's derivative_test_tol
/// \return the checker's log ("No errors detected by derivative checker" when it found none)
inline std::string derivative_check_log(nlp::Problem& p, const Eigen::VectorXd& x, const std::string& order,
                                        double tol) {
  nlp::SolverOptions o;
  o.hessian = nlp::HessianMode::Exact;
  // One file per process: CTest runs the tests that use this helper side by side.
  const std::string log = testing::TempDir() + "/mcmotion_derivative_check_" + order + "_" +
                          std::to_string(::getpid()) + ".txt";
  o.string_options["derivative_test"] = order;
  o.numeric_options["derivative_test_tol"] = tol;
  // At x itself: Ipopt's default moves the test point at random by up to 10 per variable
  // (point_perturbation_radius), where these motions' configurations make the force distribution badly
  // conditioned and forward differences of β-independent forces read 0.3-0.7 (round-off of 1e-8 steps).
  o.numeric_options["point_perturbation_radius"] = 0.0;
  o.string_options["output_file"] = log;
  o.integer_options["file_print_level"] = 5;
  o.max_iterations = 0;
  nlp::solve(p, x, o);
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  std::remove(log.c_str());
  return ss.str();
}

}  // namespace mcmotion::test
