#pragma once
/// \file
/// \brief Published passive joint moments of the lower limbs and the trunk on the human model's
/// coordinates (multibody/passive_torques.hpp has the form).
///
/// Source: the double-exponential coordinate-limit moments of Anderson & Pandy (1999), "A dynamic
/// optimization solution for vertical jumping in three dimensions", Comput. Methods Biomech. Biomed. Eng.
/// 2:201–231, with the parameter values and the damping d = 0.1 N·m·s/rad of Falisse et al. (2019),
/// "Rapid predictive simulations with complex musculoskeletal models suggest that diverse healthy and
/// pathological human gaits can emerge from similar control strategies", J. R. Soc. Interface
/// 16:20190402 (their OpenSim gait model's coordinates: hip_flexion, hip_adduction, hip_rotation,
/// knee_angle with flexion negative, ankle_angle with dorsiflexion positive, subtalar_angle,
/// lumbar_extension, lumbar_bending, lumbar_rotation):
///
/// | coordinate (source)  | k1     | k2     | k3    | k4     | θ_lower  | θ_upper | model coordinate, s |
/// |----------------------|--------|--------|-------|--------|----------|---------|---------------------|
/// | hip_flexion          | −2.44  | 5.05   | 1.51  | −21.88 | −0.6981  | 1.81    | *_hip_flexion, +1   |
/// | hip_adduction        | −0.03  | 14.94  | 0.03  | −14.94 | −0.5     | 0.5     | *_hip_abduction, −1 |
/// | hip_rotation         | −0.03  | 14.94  | 0.03  | −14.94 | −0.92    | 0.92    | *_hip_rotation, +1  |
/// | knee_angle           | −6.09  | 33.94  | 11.03 | −11.33 | −2.4     | 0.13    | *_knee, −1          |
/// | ankle_angle          | −2.03  | 38.11  | 0.18  | −12.12 | −0.74    | 0.52    | *_ankle_dorsiflexion, +1 |
/// | subtalar_angle       | −60.21 | 16.32  | 60.21 | −16.32 | −0.65    | 0.65    | *_ankle_inversion, +1 |
/// | lumbar_extension     | −0.35  | 30.72  | 0.25  | −20.36 | −0.5236  | 0.17    | lumbar_flexion, −1  |
/// | lumbar_bending       | −0.25  | 20.36  | 0.25  | −20.36 | −0.3491  | 0.3491  | lumbar_bending, +1  |
/// | lumbar_rotation      | −0.25  | 20.36  | 0.25  | −20.36 | −0.3491  | 0.3491  | lumbar_rotation, +1 |
///
/// (k in N·m and 1/rad, θ in rad.) The model's signs are those of human_model.hpp (knee > 0 flexion,
/// hip > 0 abduction, lumbar > 0 forward flexion); the symmetric moments (adduction, rotation, subtalar,
/// bending) are odd functions, so their sign does not matter. The ankle's axial rotation has no entry in
/// the source: it carries none.

#include <string>
#include <vector>

#include "mcmotion/multibody/passive_torques.hpp"

namespace mcmotion {
namespace human {

/// Damping of every passive moment (Falisse et al. 2019), N·m·s/rad.
constexpr double kPassiveDamping = 0.1;

/// \brief The passive moment of the model coordinate `coordinate` (e.g. "l_knee", "r_hip_flexion",
/// "lumbar_bending") from the table above, with damping `damping`. Throws std::invalid_argument if the
/// table has none for it.
inline PassiveCoordinateMoment published_passive_moment(const std::string& coordinate,
                                                        double damping = kPassiveDamping) {
  struct Row {
    const char* suffix;
    double k1, k2, k3, k4, lo, up, sign;
  };
  static const Row rows[] = {
      {"hip_flexion", -2.44, 5.05, 1.51, -21.88, -0.6981, 1.81, 1.0},
      {"hip_abduction", -0.03, 14.94, 0.03, -14.94, -0.5, 0.5, -1.0},
      {"hip_rotation", -0.03, 14.94, 0.03, -14.94, -0.92, 0.92, 1.0},
      {"knee", -6.09, 33.94, 11.03, -11.33, -2.4, 0.13, -1.0},
      {"ankle_dorsiflexion", -2.03, 38.11, 0.18, -12.12, -0.74, 0.52, 1.0},
      {"ankle_inversion", -60.21, 16.32, 60.21, -16.32, -0.65, 0.65, 1.0},
      {"lumbar_flexion", -0.35, 30.72, 0.25, -20.36, -0.5236, 0.17, -1.0},
      {"lumbar_bending", -0.25, 20.36, 0.25, -20.36, -0.3491, 0.3491, 1.0},
      {"lumbar_rotation", -0.25, 20.36, 0.25, -20.36, -0.3491, 0.3491, 1.0},
  };
  const bool sided = coordinate.rfind("l_", 0) == 0 || coordinate.rfind("r_", 0) == 0;
  const std::string bare = sided ? coordinate.substr(2) : coordinate;
  for (const Row& r : rows)
    if (bare == r.suffix && sided == (bare.rfind("lumbar", 0) != 0))
      return PassiveCoordinateMoment{coordinate, r.k1, r.k2, r.k3, r.k4, r.lo, r.up, r.sign, damping};
  throw std::invalid_argument("passive moments: no published moment for coordinate '" + coordinate +
                              "' (Anderson & Pandy 1999 / Falisse et al. 2019 cover *_hip_flexion, "
                              "*_hip_abduction, *_hip_rotation, *_knee, *_ankle_dorsiflexion, *_ankle_inversion, "
                              "lumbar_flexion, lumbar_bending, lumbar_rotation)");
}

/// \brief Whether the table has a moment for `coordinate`.
inline bool has_published_passive_moment(const std::string& coordinate) {
  try {
    static_cast<void>(published_passive_moment(coordinate));
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

/// \brief The published passive moments of the given model coordinates (each must be in the table).
inline PassiveTorques published_passive_torques(const Model& model, const std::vector<std::string>& coordinates,
                                                double damping = kPassiveDamping) {
  std::vector<PassiveCoordinateMoment> m;
  for (const auto& c : coordinates) m.push_back(published_passive_moment(c, damping));
  return PassiveTorques(model, std::move(m));
}

}  // namespace human
}  // namespace mcmotion
