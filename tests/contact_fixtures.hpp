#pragma once
// The humanoid with both feet (four sole corners each) and both hands (one palm point) in contact.
#include "test_utils.hpp"

namespace mcmotion::test {

inline std::vector<Contact> humanoid_contacts(const Model& m) {
  auto corners = [](double mu) {
    std::vector<ContactPoint> p;
    for (double x : {-0.05, 0.17})
      for (double y : {-0.04, 0.04}) p.push_back(ContactPoint{Eigen::Vector3d(x, y, -0.08), mu, 1.0 + x});
    return p;
  };
  return {make_contact(m, "left_foot", "l_foot", corners(0.8)), make_contact(m, "right_foot", "r_foot", corners(0.8)),
          make_contact(m, "left_hand", "l_hand", {ContactPoint{Eigen::Vector3d(0, 0, -0.08), 0.6, 0.5}}),
          make_contact(m, "right_hand", "r_hand", {ContactPoint{Eigen::Vector3d(0, 0, -0.08), 0.6, 2.0}})};
}

/// Contact Jacobian of every point (3 x nv, contact-frame rows) from frame_jacobian: an independent path.
inline Eigen::MatrixXd contact_jacobian(const Model& m, Data& d, const std::vector<Contact>& contacts,
                                        const Eigen::VectorXd& q) {
  int np = 0;
  for (const auto& c : contacts) np += static_cast<int>(c.points.size());
  Eigen::MatrixXd Jc(3 * np, m.nv());
  Eigen::MatrixXd J(6, m.nv());
  int row = 0;
  for (const auto& c : contacts) {
    compute_frame_jacobian(m, d, q, c.frame, ReferenceFrame::LocalWorldAligned, J);
    const SE3& oMc = d.oMf[c.frame];
    for (const auto& p : c.points) {
      const Eigen::Vector3d r = oMc.rotation * p.offset;
      Jc.middleRows(row, 3) = oMc.rotation.transpose() * (J.topRows(3) - skew(r) * J.bottomRows(3));
      row += 3;
    }
  }
  return Jc;
}

}  // namespace mcmotion::test
