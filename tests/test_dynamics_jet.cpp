// Dynamics identities in ceres::Jet<double, 8>: values and derivative parts.
#include "dynamics_checks.hpp"
namespace mcmotion::test {
INSTANTIATE_TYPED_TEST_SUITE_P(Jet8, DynamicsIdentities, Jet8);
}  // namespace mcmotion::test
