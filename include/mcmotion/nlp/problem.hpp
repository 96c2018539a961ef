#pragma once
/// \file
/// \brief The interface between a problem and a solver: sizes, bounds, the cost f, its gradient ∇f, the
/// constraint rows g, their Jacobian J, the Hessian of the Lagrangian H = σ∇²f + Σ λ_i ∇²g_i, their fixed
/// sparsity and a key per row. The Ipopt adapter (ipopt_solver.hpp) serves any Problem; Phase
/// (phase.hpp) and MotionProblem (motion_problem.hpp) are the library's.
///
/// Contract: every evaluation takes x of size n_variables() and throws EvaluationError when a point
/// cannot be evaluated (the solver then cuts its step back), std::invalid_argument for a wrong size.
/// Structures are fixed between changes of the formulation; values follow their order.

#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace mcmotion {
namespace nlp {

/// \brief Thrown when a point cannot be evaluated (e.g. Ω singular): the NLP solver backtracks.
struct EvaluationError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A named value (cost terms, per-term measurements).
using NamedValue = std::pair<std::string, double>;

class Problem {
 public:
  using VectorX = Eigen::VectorXd;
  virtual ~Problem() = default;

  virtual int n_variables() const = 0;
  virtual int n_constraints() = 0;
  /// \brief Bounds of x (size n_variables(); ±inf where free).
  virtual void variable_bounds(VectorX& lo, VectorX& hi) const = 0;
  /// \brief Bounds of the rows (size n_constraints(); ±inf where free; equal for an equality row).
  virtual void constraint_bounds(VectorX& lo, VectorX& hi) = 0;

  /// \return f(x)
  virtual double cost(const VectorX& x) = 0;
  /// \param grad ∇f(x), size n_variables()
  virtual void cost_gradient(const VectorX& x, VectorX& grad) = 0;
  /// \param g the rows at x, size n_constraints()
  virtual void constraints(const VectorX& x, VectorX& g) = 0;

  /// \brief (row, column) of every nonzero of J.
  virtual void jacobian_structure(std::vector<int>& rows, std::vector<int>& cols) = 0;
  virtual int jacobian_nnz() = 0;
  /// \param values J(x) in the order of jacobian_structure, size jacobian_nnz()
  virtual void constraint_jacobian(const VectorX& x, VectorX& values) = 0;

  /// \brief (row, column) of every nonzero of H's lower triangle (row ≥ column).
  virtual void hessian_structure(std::vector<int>& rows, std::vector<int>& cols) = 0;
  virtual int hessian_nnz() = 0;
  /// \param lambda one multiplier per row (size n_constraints())
  /// \param values H in the order of hessian_structure, size hessian_nnz()
  virtual void lagrangian_hessian(const VectorX& x, double sigma, const VectorX& lambda, VectorX& values) = 0;
  /// \return empty if the exact Hessian is available at x, else why not (the solver then approximates it)
  virtual std::string exact_hessian_unavailable(const VectorX& x) = 0;

  /// \return one key per row, equal for the same row of two problems built alike (carries multipliers)
  virtual std::vector<std::string> row_keys() = 0;
  /// \return the cost's parts at the last evaluated x as (name, value); they sum to f
  virtual std::vector<NamedValue> cost_parts() const = 0;
  /// \return the number of rows of each group of rows (constraint term, "linear", "junction", …)
  virtual std::map<std::string, int> rows_per_group() = 0;
};

}  // namespace nlp
}  // namespace mcmotion
