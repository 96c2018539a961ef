#pragma once
/// \file
/// \brief The whole-body model of the paper's Table II-A, built from de Leva (1996) for a subject's
/// mass, height and sex: floating pelvis; spherical lumbar (torso), neck (head), shoulders, hips and
/// ankles; revolute elbows, forearm pronation/supination, wrists and knees (6 + 32 dof; 6 + 29 with the
/// head locked).
///
/// Zero posture: standing upright, arms hanging with the palms facing the thighs (forearms neutral),
/// x forward, y to the left, z up; the pelvis frame is at the mid-hip joint centre. Every coordinate is
/// signed so that the same value means the same anatomical motion on both sides (mirror symmetry maps
/// l_* to r_* unchanged; see mirror_configuration):
///   *_flexion > 0 flexion (trunk/neck: forward bending), *_abduction > 0 abduction, *_rotation > 0
///   internal rotation, lumbar/neck_bending > 0 to the right (left side: the mirror), *_pronation > 0
///   pronation, *_knee > 0 knee flexion, *_ankle_dorsiflexion > 0 dorsiflexion, *_ankle_inversion > 0
///   inversion. Spherical joints use Euler axes (flexion, abduction, rotation): singular only at ±90°
///   of abduction.

#include <map>
#include <string>

#include "mcmotion/algorithm/center_of_mass.hpp"
#include "mcmotion/algorithm/frames.hpp"
#include "mcmotion/contact/contact.hpp"
#include "mcmotion/human/anthropometry.hpp"
#include "mcmotion/multibody/lock_joints.hpp"

namespace mcmotion {
namespace human {

struct Subject {
  double mass = 75.0;    ///< kg
  double height = 1.75;  ///< m (stature)
  Sex sex = Sex::Male;
  /// Optional per-segment overrides (segment names of de_leva_table: "head", "thigh", ...; bilateral
  /// segments are set on both sides): length in m, mass in kg (the total mass then changes accordingly).
  std::map<std::string, double> length_override, mass_override;
  /// coordinate name -> torque limit (N·m), replacing the scaled table value (e.g. a measured strength)
  std::map<std::string, double> effort_override;
};

struct BuildOptions {
  bool lock_head = false;  ///< lock the neck at zero (the paper keeps the head fixed; the SPT study sets it)
};

/// \brief The built model with what was used to build it.
struct HumanModel {
  Model model;
  Subject subject;
  std::array<double, kSegmentCount> length{}, mass{};  ///< per segment (one side), m and kg
  double ankle_height = 0, hip_height = 0;             ///< standing: ankle and hip joint centres above the floor
  Eigen::VectorXd standing, sitting;                   ///< reference postures
  double seat_height = 0;                              ///< height of the seat frame in the sitting posture
};

namespace detail {
/// Geometry not given by de Leva, as fractions of stature H. Sources: Drillis & Contini (1966), as
/// reproduced in Winter, Biomechanics and Motor Control of Human Movement (4th ed. 2009), Fig. 4.1: ankle
/// height 0.039 H, foot breadth 0.055 H, shoulder (biacromial) breadth 0.259 H. The rest are our
/// assumptions, stated here: shoulder joint centres 20 % inside the acromia (half distance 0.104 H) and
/// 0.02 H below the suprasternale; hip joint centres 0.05 H from the midline; the ischial seat point
/// 0.05 H below and 0.01 H behind the hip joint centres; the heel 20 % of the foot length behind the ankle
/// and the metatarsal heads at 60 % in front of it; the palm 50 % down the hand, its surface 0.0086 H
/// (half a hand thickness) medial of the hand axis; the palm's load-bearing patch from the heel of the
/// hand (20 % of de Leva's hand length, wrist centre to 3rd metacarpale) to the metacarpal heads (95 %),
/// 0.04 H wide (a hand breadth is about 0.05 H; the corners sit inside the edge). The neck closes the stature: vertex
/// at H. Seat contacts, also assumptions: the ischial tuberosities 0.035 H from the midline (about 12 cm apart
/// for 1.75 m; the seat frame's point, kSeatBelowHip and kSeatBehindHip, is their midpoint), each under a
/// buttock patch 0.04 H square centred on it; the posterior thigh surface 0.05 H (kSeatBelowHip) from the femur
/// axis, so that in the sitting posture (thighs horizontal) both patches lie in the seat's plane, with a thigh
/// patch from 20 % to 60 % of the thigh length (the distal thigh is free of the seat when the feet are on the
/// floor) and 0.04 H wide, centred on the femur axis.
constexpr double kAnkleHeight = 0.039, kFootBreadth = 0.055, kShoulderHalfWidth = 0.5 * 0.259 * 0.8,
                 kShoulderBelowSuprasternale = 0.02, kHipHalfWidth = 0.05, kSeatBelowHip = 0.05, kSeatBehindHip = 0.01,
                 kHeelBehindAnkle = 0.2, kToeInFrontOfAnkle = 0.6, kPalmSurface = 0.0086, kPalmHeel = 0.20,
                 kPalmKnuckles = 0.95, kPalmBreadth = 0.04, kIschialHalfWidth = 0.035, kButtockPatch = 0.04,
                 kThighSeatProximal = 0.20, kThighSeatDistal = 0.60, kThighSeatBreadth = 0.04;

inline double deg(double d) { return d * M_PI / 180.0; }

/// Inertia of a segment of mass m and length L lying along `axis_long` with radii (% of L).
inline Inertia segment_inertia(double m, double L, const Eigen::Vector3d& com, const SegmentParameters& p,
                               int axis_long, int axis_sag) {
  Eigen::Vector3d I = Eigen::Vector3d::Zero();
  const int axis_trans = 3 - axis_long - axis_sag;
  I[axis_sag] = m * std::pow(p.r_sagittal / 100.0 * L, 2);
  I[axis_trans] = m * std::pow(p.r_transverse / 100.0 * L, 2);
  I[axis_long] = m * std::pow(p.r_longitudinal / 100.0 * L, 2);
  return Inertia(m, com, I.asDiagonal());
}

struct Limits3 {
  double lo[3], hi[3], effort[3];
};
}  // namespace detail

/// Body mass and height accepted by build_model: beyond every human (the tables are for adults; the
/// bounds keep every derived quantity finite and the model's name printable).
constexpr double kMaxSubjectMass = 1000.0;  ///< kg
constexpr double kMaxSubjectHeight = 3.0;   ///< m

/// \brief Throws std::invalid_argument unless 0 < mass <= kMaxSubjectMass and 0 < height <= kMaxSubjectHeight.
inline void check_subject(const Subject& subject) {
  if (!(subject.mass > 0.0 && subject.mass <= kMaxSubjectMass))
    throw std::invalid_argument("human model: mass must be in (0, " + std::to_string(int(kMaxSubjectMass)) +
                                "] kg, not " + std::to_string(subject.mass));
  if (!(subject.height > 0.0 && subject.height <= kMaxSubjectHeight))
    throw std::invalid_argument("human model: height must be in (0, " + std::to_string(int(kMaxSubjectHeight)) +
                                "] m, not " + std::to_string(subject.height));
}

/// \brief Builds the model. Throws std::invalid_argument on a mass or height out of check_subject's range
/// (NaN included), an override of an unknown segment, or a non-positive override.
inline HumanModel build_model(const Subject& subject, const BuildOptions& options = {}) {
  using namespace detail;
  check_subject(subject);
  const auto& table = de_leva_table(subject.sex);
  const ReferenceSubject ref = reference_subject(subject.sex);
  HumanModel hm;
  hm.subject = subject;
  const double H = subject.height, k = H / ref.height_m;
  for (int s = 0; s < kSegmentCount; ++s) {
    hm.length[s] = table[s].length_mm / 1000.0 * k;
    hm.mass[s] = table[s].mass_percent / 100.0 * subject.mass;
  }
  auto apply = [&](const std::map<std::string, double>& ov, std::array<double, kSegmentCount>& dst, const char* what) {
    for (const auto& [name, value] : ov) {
      int s = 0;
      while (s < kSegmentCount && name != table[s].name) ++s;
      if (s == kSegmentCount)
        throw std::invalid_argument(std::string("human model: ") + what + " override for unknown segment '" + name +
                                    "'");
      if (!(value > 0.0) || !std::isfinite(value))
        throw std::invalid_argument(std::string("human model: ") + what + " override of '" + name +
                                    "' must be positive");
      dst[s] = value;
    }
  };
  apply(subject.length_override, hm.length, "length");
  apply(subject.mass_override, hm.mass, "mass");
  const auto& L = hm.length;
  const auto& M = hm.mass;
  // Strength scaling: linear in body mass from a 75 kg man; women 52 % (upper body) and 66 % (lower body)
  // of men's strength (Miller et al. 1993, Eur. J. Appl. Physiol. 66:254-262).
  const double s_up = subject.mass / 75.0 * (subject.sex == Sex::Female ? 0.52 : 1.0);
  const double s_low = subject.mass / 75.0 * (subject.sex == Sex::Female ? 0.66 : 1.0);
  const double vmax =
      10.0;  // rad/s, every joint: an assumption (about the top speed of isokinetic dynamometry, 500 deg/s)

  ModelBuilder b("human_" + std::string(subject.sex == Sex::Male ? "male_" : "female_") +
                 std::to_string(int(std::round(subject.mass))) + "kg");
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ey = Eigen::Vector3d::UnitY(), ez = Eigen::Vector3d::UnitZ();
  auto trans = [](double x, double y, double z) { return SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, y, z)); };
  auto lim3 = [&](const Limits3& l, double scale) {
    JointLimits r{Eigen::Vector3d(deg(l.lo[0]), deg(l.lo[1]), deg(l.lo[2])),
                  Eigen::Vector3d(deg(l.hi[0]), deg(l.hi[1]), deg(l.hi[2])), Eigen::Vector3d::Constant(vmax),
                  scale * Eigen::Vector3d(l.effort[0], l.effort[1], l.effort[2])};
    return r;
  };
  auto lim1 = [&](double lo, double hi, double effort) {
    return JointLimits{Eigen::VectorXd::Constant(1, deg(lo)), Eigen::VectorXd::Constant(1, deg(hi)),
                       Eigen::VectorXd::Constant(1, vmax), Eigen::VectorXd::Constant(1, effort)};
  };
  auto axes = [](const Eigen::Vector3d& a, const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
    Eigen::Matrix3d A;
    A << a, c, d;
    return A;
  };
  auto names3 = [](const std::string& j, const char* a, const char* c, const char* d) {
    return std::vector<std::string>{j + "_" + a, j + "_" + c, j + "_" + d};
  };

  // Pelvis = lower trunk (omphalion -> mid-hip JC); frame at the mid-hip JC, com 61.15 % (male) down from the
  // omphalion.
  const double Llt = L[kLowerTrunk], Lmt = L[kMidTrunk], Lut = L[kUpperTrunk];
  const int pelvis = b.add_joint(
      0, JointModel::floating(), SE3::Identity(), "root_joint", "pelvis",
      segment_inertia(M[kLowerTrunk], Llt, Eigen::Vector3d(0, 0, Llt * (1 - table[kLowerTrunk].com_percent / 100)),
                      table[kLowerTrunk], 2, 0),
      {}, {"pelvis_tx", "pelvis_ty", "pelvis_tz", "pelvis_rx", "pelvis_ry", "pelvis_rz"});
  // Torso = mid trunk + upper trunk, frame at the omphalion (lumbar joint).
  // Sources of the ranges of motion: AAOS, Joint Motion: Method of Measuring and Recording (1965);
  // torques: representative peak isometric values for a 75 kg man after Anderson, Madigan & Nussbaum (2007),
  // J. Biomech. 40:3105 (hip, knee, ankle) and Chaffin, Andersson & Martin, Occupational Biomechanics (trunk,
  // shoulder, elbow, wrist); the limit is the larger of the two directions.
  const Inertia torso_I =
      segment_inertia(M[kMidTrunk], Lmt, Eigen::Vector3d(0, 0, Lmt * (1 - table[kMidTrunk].com_percent / 100)),
                      table[kMidTrunk], 2, 0) +
      segment_inertia(M[kUpperTrunk], Lut,
                      Eigen::Vector3d(0, 0, Lmt + Lut * (1 - table[kUpperTrunk].com_percent / 100)), table[kUpperTrunk],
                      2, 0);
  const int torso = b.add_joint(pelvis, JointModel::spherical(axes(ey, ex, ez)), trans(0, 0, Llt), "lumbar", "torso",
                                torso_I, lim3({{-25, -35, -45}, {80, 35, 45}, {250, 200, 80}}, s_up),
                                names3("lumbar", "flexion", "bending", "rotation"));
  // Head (vertex -> mid-gonion, com 59.76 % from the vertex) on a neck that closes the stature.
  hm.ankle_height = kAnkleHeight * H;
  hm.hip_height = hm.ankle_height + L[kShank] + L[kThigh];
  const double suprasternale = Lmt + Lut;  // in the torso frame
  const double neck = H - (hm.hip_height + Llt + suprasternale + L[kHead]);
  if (!(neck > 0.0)) throw std::invalid_argument("human model: the segment lengths exceed the stature");
  const int head = b.add_joint(
      torso, JointModel::spherical(axes(ey, ex, ez)), trans(0, 0, suprasternale), "neck", "head",
      segment_inertia(M[kHead], L[kHead], Eigen::Vector3d(0, 0, neck + L[kHead] * (1 - table[kHead].com_percent / 100)),
                      table[kHead], 2, 0),
      lim3({{-45, -45, -60}, {45, 45, 60}, {40, 40, 20}}, s_up), names3("neck", "flexion", "bending", "rotation"));
  b.add_frame("head_top", head, trans(0, 0, neck + L[kHead]));

  int thigh_joint[2] = {0, 0};
  for (int side = 0; side < 2; ++side) {
    const std::string p = side == 0 ? "l_" : "r_";
    const double sy = side == 0 ? 1.0 : -1.0;  // lateral direction
    // Arm.
    const int ua =
        b.add_joint(torso, JointModel::spherical(axes(-ey, sy * ex, -sy * ez)),
                    trans(0, sy * kShoulderHalfWidth * H, suprasternale - kShoulderBelowSuprasternale * H),
                    p + "shoulder", p + "upper_arm",
                    segment_inertia(M[kUpperArm], L[kUpperArm],
                                    Eigen::Vector3d(0, 0, -L[kUpperArm] * table[kUpperArm].com_percent / 100),
                                    table[kUpperArm], 2, 0),
                    lim3({{-60, -30, -90}, {180, 180, 70}, {90, 90, 50}}, s_up),
                    names3(p + "shoulder", "flexion", "abduction", "rotation"));
    const int elbow = b.add_joint(ua, JointModel::revolute(-ey), trans(0, 0, -L[kUpperArm]), p + "elbow",
                                  p + "elbow_link", Inertia::Zero(), lim1(0, 150, 80 * s_up));
    const int fa = b.add_joint(
        elbow, JointModel::revolute(-sy * ez), SE3::Identity(), p + "pronation", p + "forearm",
        segment_inertia(M[kForearm], L[kForearm],
                        Eigen::Vector3d(0, 0, -L[kForearm] * table[kForearm].com_percent / 100), table[kForearm], 2, 0),
        lim1(-80, 80, 12 * s_up));
    const int hand = b.add_joint(
        fa, JointModel::revolute(-sy * ex), trans(0, 0, -L[kForearm]), p + "wrist", p + "hand",
        segment_inertia(M[kHand], L[kHand], Eigen::Vector3d(0, 0, -L[kHand] * table[kHand].com_percent / 100),
                        table[kHand], 2, 0),
        lim1(-70, 80, 20 * s_up));
    // Palm: z into the hand (from the medial palm surface towards the back of the hand), x towards the fingers.
    Eigen::Matrix3d Rpalm;
    Rpalm.col(0) = -ez;
    Rpalm.col(2) = sy * ey;
    Rpalm.col(1) = Rpalm.col(2).cross(Rpalm.col(0));
    b.add_frame(p + "palm", hand, SE3(Rpalm, Eigen::Vector3d(0, -sy * kPalmSurface * H, -0.5 * L[kHand])));
    // Palm patch corners (the thumb is forward, +x, in the zero posture on both sides).
    for (const auto& [name, f] : {std::pair<const char*, double>{"heel", kPalmHeel}, {"knuckles", kPalmKnuckles}})
      for (const auto& [edge, x] :
           {std::pair<const char*, double>{"thumb", 0.5 * kPalmBreadth * H}, {"little", -0.5 * kPalmBreadth * H}})
        b.add_frame(p + "palm_" + name + "_" + edge, hand, trans(x, -sy * kPalmSurface * H, -f * L[kHand]));
    b.add_frame(p + "shoulder_center", ua, SE3::Identity());
    b.add_frame(p + "elbow_center", fa, SE3::Identity());
    b.add_frame(p + "wrist_center", hand, SE3::Identity());
    // Leg.
    const int th = b.add_joint(
        pelvis, JointModel::spherical(axes(-ey, sy * ex, -sy * ez)), trans(0, sy * kHipHalfWidth * H, 0), p + "hip",
        p + "thigh",
        segment_inertia(M[kThigh], L[kThigh], Eigen::Vector3d(0, 0, -L[kThigh] * table[kThigh].com_percent / 100),
                        table[kThigh], 2, 0),
        lim3({{-30, -30, -45}, {120, 45, 45}, {250, 150, 80}}, s_low),
        names3(p + "hip", "flexion", "abduction", "rotation"));
    thigh_joint[side] = th;
    const int sh = b.add_joint(
        th, JointModel::revolute(ey), trans(0, 0, -L[kThigh]), p + "knee", p + "shank",
        segment_inertia(M[kShank], L[kShank], Eigen::Vector3d(0, 0, -L[kShank] * table[kShank].com_percent / 100),
                        table[kShank], 2, 0),
        lim1(0, 135, 250 * s_low));
    const double Lf = L[kFoot], ha = hm.ankle_height;
    const Eigen::Vector3d foot_com((-kHeelBehindAnkle + table[kFoot].com_percent / 100) * Lf, 0, -0.5 * ha);
    const int foot = b.add_joint(sh, JointModel::spherical(axes(-ey, -sy * ex, -sy * ez)), trans(0, 0, -L[kShank]),
                                 p + "ankle", p + "foot", segment_inertia(M[kFoot], Lf, foot_com, table[kFoot], 0, 2),
                                 lim3({{-50, -15, -30}, {20, 35, 30}, {200, 60, 40}}, s_low),
                                 names3(p + "ankle", "dorsiflexion", "inversion", "rotation"));
    b.add_frame(p + "sole", foot, trans(0, 0, -ha));  // z up: the floor pushes into the foot
    const double half = 0.5 * kFootBreadth * H;
    for (const auto& [name, x] :
         {std::pair<const char*, double>{"heel", -kHeelBehindAnkle * Lf}, {"toe", kToeInFrontOfAnkle * Lf}})
      for (const auto& [lat, y] : {std::pair<const char*, double>{"lateral", sy * half}, {"medial", -sy * half}})
        b.add_frame(p + "sole_" + name + "_" + lat, foot, trans(x, y, -ha));
    b.add_frame(p + "hip_center", th, SE3::Identity());
    b.add_frame(p + "knee_center", sh, SE3::Identity());
    b.add_frame(p + "ankle_center", foot, SE3::Identity());
  }
  b.add_frame("seat", pelvis, trans(-kSeatBehindHip * H, 0, -kSeatBelowHip * H));  // "back" frame at the buttocks, z up
  // Seat contacts (after every other frame, so that those keep their indices): per side a buttock patch on the
  // pelvis (z up) and a thigh patch on the posterior thigh (z along the thigh's x axis: up when seated, x
  // along the thigh towards the knee, y to the left).
  for (int side = 0; side < 2; ++side) {
    const std::string p = side == 0 ? "l_" : "r_";
    const double sy = side == 0 ? 1.0 : -1.0;
    const Eigen::Vector3d ischium(-kSeatBehindHip * H, sy * kIschialHalfWidth * H, -kSeatBelowHip * H);
    b.add_frame(p + "buttock", pelvis, SE3(Eigen::Matrix3d::Identity(), ischium));
    const double half = 0.5 * kButtockPatch * H;
    for (const auto& [name, x] : {std::pair<const char*, double>{"posterior", -half}, {"anterior", half}})
      for (const auto& [lat, y] : {std::pair<const char*, double>{"lateral", sy * half}, {"medial", -sy * half}})
        b.add_frame(p + "buttock_" + name + "_" + lat, pelvis, trans(ischium.x() + x, ischium.y() + y, ischium.z()));
    Eigen::Matrix3d R;  // columns: the frame's axes in the thigh frame (x = -z_thigh, y = y_thigh, z = x_thigh)
    R << 0, 0, 1, 0, 1, 0, -1, 0, 0;
    const double Lt = L[kThigh], mid = 0.5 * (kThighSeatProximal + kThighSeatDistal) * Lt;
    b.add_frame(p + "thigh_seat", thigh_joint[side], SE3(R, Eigen::Vector3d(-kSeatBelowHip * H, 0, -mid)));
    const double w = 0.5 * kThighSeatBreadth * H;
    for (const auto& [name, f] :
         {std::pair<const char*, double>{"proximal", kThighSeatProximal}, {"distal", kThighSeatDistal}})
      for (const auto& [lat, y] : {std::pair<const char*, double>{"lateral", sy * w}, {"medial", -sy * w}})
        b.add_frame(p + "thigh_seat_" + name + "_" + lat, thigh_joint[side], trans(-kSeatBelowHip * H, y, -f * Lt));
  }
  Model full = b.build();
  // Reference postures (full model).
  Eigen::VectorXd standing = Eigen::VectorXd::Zero(full.nv());
  standing[2] = hm.hip_height;
  Eigen::VectorXd sitting = standing;
  for (const char* s : {"l_", "r_"}) {
    sitting[full.idx_v(std::string(s) + "hip_flexion")] = M_PI / 2;
    sitting[full.idx_v(std::string(s) + "knee")] = M_PI / 2;
  }
  // Thighs horizontal, shanks vertical, feet flat: the hip JC is one shank + ankle height above the floor,
  // and the feet are one thigh length in front of it.
  sitting[0] = -L[kThigh];
  sitting[2] = hm.ankle_height + L[kShank];
  hm.seat_height = sitting[2] - kSeatBelowHip * H;
  if (options.lock_head) {
    hm.model = lock_joints(full, {"neck"}, standing);
    hm.standing = reduce_configuration(full, hm.model, standing);
    hm.sitting = reduce_configuration(full, hm.model, sitting);
  } else {
    hm.model = std::move(full);
    hm.standing = standing;
    hm.sitting = sitting;
  }
  for (const auto& [name, limit] : subject.effort_override) {
    try {
      hm.model = hm.model.with_effort_limit(name, limit);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("human model: effort override: ") + e.what());
    }
  }
  (void)torso;
  return hm;
}

/// \brief The configuration mirrored through the sagittal plane (left <-> right): the pelvis y, roll and
/// yaw and the trunk/neck bending and rotation change sign; every other coordinate swaps sides unchanged.
/// The same map applies to velocities, accelerations and joint torques.
inline Eigen::VectorXd mirror_configuration(const Model& model, const Eigen::VectorXd& q) {
  if (q.size() != model.nv()) throw std::invalid_argument("mirror_configuration: wrong size");
  Eigen::VectorXd r(q.size());
  for (int k = 0; k < model.nv(); ++k) {
    const std::string& n = model.coordinate_name(k);
    if (n.rfind("l_", 0) == 0 || n.rfind("r_", 0) == 0) {
      r[model.idx_v((n[0] == 'l' ? "r_" : "l_") + n.substr(2))] = q[k];
    } else {
      const bool flip = n == "pelvis_ty" || n == "pelvis_rx" || n == "pelvis_rz" ||
                        n.find("_bending") != std::string::npos || (n.find("_rotation") != std::string::npos);
      r[k] = flip ? -q[k] : q[k];
    }
  }
  return r;
}

namespace detail {
/// Corner frames `prefix + name` as points in the frame `base` (fixed on the same body), with `mu`, `alpha`.
inline std::vector<ContactPoint> corner_points(const HumanModel& h, const std::string& base, const std::string& prefix,
                                               const std::vector<const char*>& names, double mu, double alpha) {
  Data d(h.model);
  forward_kinematics(h.model, d, h.sitting);  // any posture: the corners are fixed on their body
  update_frame_placements(h.model, d);
  const SE3& frame = d.oMf[h.model.frame_id(base)];
  std::vector<ContactPoint> corners;
  for (const char* k : names)
    corners.push_back(ContactPoint{frame.actInv(d.oMf[h.model.frame_id(prefix + k)].translation), mu, alpha});
  return corners;
}
inline void check_side(const char* who, const std::string& side) {
  if (side != "l_" && side != "r_")
    throw std::invalid_argument(std::string(who) + ": side must be \"l_\" or \"r_\", not '" + side + "'");
}
}  // namespace detail

/// \brief The four sole corners of a foot (`side` "l_" or "r_": heel lateral, heel medial, toe lateral, toe
/// medial) as contact points in its sole frame, with friction coefficient `mu` and weight `alpha` (eq. 10).
inline std::vector<ContactPoint> sole_corners(const HumanModel& h, const std::string& side, double mu, double alpha) {
  detail::check_side("sole_corners", side);
  return detail::corner_points(h, side + "sole", side + "sole_",
                               {"heel_lateral", "heel_medial", "toe_lateral", "toe_medial"}, mu, alpha);
}

/// \brief The four corners of a palm's load-bearing patch (heel of the hand to the metacarpal heads; heel
/// thumb side, heel little-finger side, knuckles thumb side, knuckles little-finger side) as contact points
/// in the palm frame. A hand pressing or gripping a handle spreads its load over this patch, so the contact
/// carries a couple as well as a force, as a foot does; one point at the palm centre cannot.
inline std::vector<ContactPoint> palm_corners(const HumanModel& h, const std::string& side, double mu, double alpha) {
  detail::check_side("palm_corners", side);
  return detail::corner_points(h, side + "palm", side + "palm_",
                               {"heel_thumb", "heel_little", "knuckles_thumb", "knuckles_little"}, mu, alpha);
}

/// \brief The four corners of a buttock's load-bearing patch on a seat (`side` "l_" or "r_": posterior
/// lateral, posterior medial, anterior lateral, anterior medial; 0.04 H square, centred under the ischial
/// tuberosity) as contact points in the side's buttock frame (on the pelvis, z up when the pelvis is upright),
/// with friction coefficient `mu` and weight `alpha` (eq. 10).
/// \return 4 points, non-collinear: the patch carries a couple as well as a force, as a foot does.
inline std::vector<ContactPoint> buttock_corners(const HumanModel& h, const std::string& side, double mu,
                                                 double alpha) {
  detail::check_side("buttock_corners", side);
  return detail::corner_points(h, side + "buttock", side + "buttock_",
                               {"posterior_lateral", "posterior_medial", "anterior_lateral", "anterior_medial"}, mu,
                               alpha);
}

/// \brief The four corners of the posterior thigh patch that rests on a seat (proximal lateral, proximal
/// medial, distal lateral, distal medial; from 20 % to 60 % of the thigh length, 0.04 H wide) as contact points
/// in the side's thigh-seat frame (on the thigh; z up and x towards the knee when seated with the thigh
/// horizontal). In the sitting posture these and the buttock corners lie in the seat's plane.
/// \return 4 points, non-collinear.
inline std::vector<ContactPoint> thigh_seat_corners(const HumanModel& h, const std::string& side, double mu,
                                                    double alpha) {
  detail::check_side("thigh_seat_corners", side);
  return detail::corner_points(h, side + "thigh_seat", side + "thigh_seat_",
                               {"proximal_lateral", "proximal_medial", "distal_lateral", "distal_medial"}, mu, alpha);
}

}  // namespace human
}  // namespace mcmotion
