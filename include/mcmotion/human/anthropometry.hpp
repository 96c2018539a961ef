#pragma once
/// \file
/// \brief Segment inertia parameters of de Leva (1996), Table 4: P. de Leva, "Adjustments to
/// Zatsiorsky–Seluyanov's segment inertia parameters", J. Biomech. 29(9):1223–1230.
/// Transcribed from two public copies (R. Gurchiek's MATLAB table, 2018; pyomeca/biobuddy de_leva.py);
/// where they differ (female head mass, female foot longitudinal radius) Gurchiek's 6.68 % and 13.9 % are used.
///
/// Endpoint set (one per segment, used consistently): head vertex -> mid-gonion; trunk split into the
/// upper (suprasternale -> xiphoid), mid (xiphoid -> omphalion) and lower (omphalion -> mid-hip joint
/// centre) trunk; shank knee -> ankle joint centre; foot heel -> toe tip. The torso body of the model is
/// the upper + mid trunk, the pelvis body the lower trunk.
///
/// Radii of gyration: "sagittal" is about the segment's sagittal (antero-posterior in anatomical position)
/// axis, "transverse" about its medio-lateral axis, "longitudinal" about its long axis. (The trunk, wider
/// than deep, has sagittal > transverse, which fixes this reading; Gurchiek's header discusses the
/// ambiguity.) For the foot, whose long axis is antero-posterior, "sagittal" is the vertical axis.

#include <array>
#include <string>

namespace mcmotion {
namespace human {

enum class Sex { Male, Female };

/// One row of de Leva's Table 4 for one sex.
struct SegmentParameters {
  const char* name;
  double mass_percent;  ///< % of body mass
  double com_percent;   ///< % of the segment length from the proximal (first-named) endpoint
  double r_sagittal, r_transverse, r_longitudinal;  ///< % of the segment length
  double length_mm;                                 ///< length for the reference subject
};

enum Segment {
  kHead,
  kUpperTrunk,
  kMidTrunk,
  kLowerTrunk,
  kUpperArm,
  kForearm,
  kHand,
  kThigh,
  kShank,
  kFoot,
  kSegmentCount
};

/// Reference subjects of de Leva (1996).
struct ReferenceSubject {
  double mass_kg, height_m;
};
inline ReferenceSubject reference_subject(Sex sex) {
  return sex == Sex::Male ? ReferenceSubject{73.0, 1.741} : ReferenceSubject{61.9, 1.735};
}

/// \brief de Leva (1996) Table 4 (see the file comment for the endpoints).
inline const std::array<SegmentParameters, kSegmentCount>& de_leva_table(Sex sex) {
  static const std::array<SegmentParameters, kSegmentCount> male = {{
      {"head", 6.94, 59.76, 36.2, 37.6, 31.2, 203.3},
      {"upper_trunk", 15.96, 29.99, 71.6, 45.4, 65.9, 170.7},
      {"mid_trunk", 16.33, 45.02, 48.2, 38.3, 46.8, 215.5},
      {"lower_trunk", 11.17, 61.15, 61.5, 55.1, 58.7, 145.7},
      {"upper_arm", 2.71, 57.72, 28.5, 26.9, 15.8, 281.7},
      {"forearm", 1.62, 45.74, 27.6, 26.5, 12.1, 268.9},
      {"hand", 0.61, 79.00, 62.8, 51.3, 40.1, 86.2},
      {"thigh", 14.16, 40.95, 32.9, 32.9, 14.9, 422.2},
      {"shank", 4.33, 43.95, 25.1, 24.6, 10.2, 440.3},
      {"foot", 1.37, 44.15, 25.7, 24.5, 12.4, 258.1},
  }};
  static const std::array<SegmentParameters, kSegmentCount> female = {{
      {"head", 6.68, 58.94, 33.0, 35.9, 31.8, 200.2},
      {"upper_trunk", 15.45, 20.77, 74.6, 50.2, 71.8, 142.5},
      {"mid_trunk", 14.65, 45.12, 43.3, 35.4, 41.5, 205.3},
      {"lower_trunk", 12.47, 49.20, 43.3, 40.2, 44.4, 181.5},
      {"upper_arm", 2.55, 57.54, 27.8, 26.0, 14.8, 275.1},
      {"forearm", 1.38, 45.59, 26.1, 25.7, 9.4, 264.3},
      {"hand", 0.56, 74.74, 53.1, 45.4, 33.5, 78.0},
      {"thigh", 14.78, 36.12, 36.9, 36.4, 16.2, 368.5},
      {"shank", 4.81, 43.52, 26.7, 26.3, 9.2, 438.6},
      {"foot", 1.29, 40.14, 29.9, 27.9, 13.9, 228.3},
  }};
  return sex == Sex::Male ? male : female;
}

/// \brief Sum of the mass fractions over the whole body (bilateral segments twice), in %.
inline double total_mass_percent(Sex sex) {
  double s = 0;
  for (int k = 0; k < kSegmentCount; ++k) s += de_leva_table(sex)[k].mass_percent * (k >= kUpperArm ? 2 : 1);
  return s;
}

}  // namespace human
}  // namespace mcmotion
