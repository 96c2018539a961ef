#pragma once
/// \file
/// \brief Settings of the interval-mode refinement (solve_refined.hpp), without Ipopt.

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "mcmotion/nlp/term_set.hpp"

namespace mcmotion {
namespace nlp {

struct RefineOptions {
  double truncation_tolerance = 1e-3;  ///< pieces whose truncation is above (in the rows' units) are halved
  int max_rounds = 3;                  ///< re-solves after halving pieces or adding spans
  /// >= 0: pieces only on the knot spans where an interval row comes within this distance of its bounds
  /// (checked at the start and after every solve; the other spans keep grid rows); < 0: every span
  double focus_margin = -1.0;
  /// Per-term overrides (term name -> value) for terms in other units, e.g. placement rows in m and rad
  /// beside torques in N·m. A negative focus margin for a term: its rows never call for pieces.
  std::map<std::string, double> term_truncation_tolerance, term_focus_margin;

  double truncation_for(const std::string& term) const {
    return lookup(term_truncation_tolerance, term, truncation_tolerance);
  }
  double focus_for(const std::string& term) const { return lookup(term_focus_margin, term, focus_margin); }
  /// The two as callables for MotionProblem (they refer to these options: use them while the options live).
  TermValue truncation() const {
    return [this](const std::string& t) { return truncation_for(t); };
  }
  TermValue focus() const {
    return [this](const std::string& t) { return focus_for(t); };
  }
  /// \brief Throws std::invalid_argument when a per-term override names no term of `terms` (a typo such
  /// as "contact_placment_band" would otherwise be ignored).
  /// \param terms the names of the problem's constraint terms
  void check_term_names(const std::vector<std::string>& terms) const {
    const std::pair<const char*, const std::map<std::string, double>*> maps[] = {
        {"term_truncation_tolerance", &term_truncation_tolerance}, {"term_focus_margin", &term_focus_margin}};
    for (const auto& [what, m] : maps)
      for (const auto& [name, value] : *m)
        if (std::find(terms.begin(), terms.end(), name) == terms.end()) {
          std::string known;
          for (const auto& t : terms) known += (known.empty() ? "" : ", ") + t;
          throw std::invalid_argument(std::string("refine options: ") + what + ": no constraint term called '" +
                                      name + "' (" + known + ")");
        }
  }

 private:
  static double lookup(const std::map<std::string, double>& m, const std::string& k, double fallback) {
    const auto it = m.find(k);
    return it == m.end() ? fallback : it->second;
  }
};

}  // namespace nlp
}  // namespace mcmotion
