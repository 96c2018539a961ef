#pragma once
/// \file
/// \brief Which solver factors Ipopt's KKT (augmented) system, and whether the condensed one is built:
/// MCMOTION_HAVE_CONDENSED_KKT is 1 when Ipopt's internal headers are on the include path (cmake/
/// mcmotionIpopt.cmake puts them there when scripts/install_deps.sh has unpacked them), 0 otherwise.

#if __has_include(<IpAugSystemSolver.hpp>) && __has_include(<IpAlgBuilder.hpp>) && __has_include(<IpTripletHelper.hpp>)
#define MCMOTION_HAVE_CONDENSED_KKT 1
#else
#define MCMOTION_HAVE_CONDENSED_KKT 0
#endif

namespace mcmotion {
namespace nlp {

/// The solver of Ipopt's KKT (augmented) system.
enum class KktSolver {
  Mumps,     ///< Ipopt's MUMPS on the whole sparse augmented system (n + 2·m_d + m_c rows)
  Condensed  ///< The inequality block condensed into the primal one, dense Bunch–Kaufman on n + m_c rows
             ///< (condensed_kkt.hpp, ipopt_condensed_solver.hpp); needs MCMOTION_HAVE_CONDENSED_KKT
};

/// Condensed where it is built, else Mumps.
constexpr KktSolver best_available_kkt_solver() {
  return MCMOTION_HAVE_CONDENSED_KKT ? KktSolver::Condensed : KktSolver::Mumps;
}

}  // namespace nlp
}  // namespace mcmotion
