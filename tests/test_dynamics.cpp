// Dynamics identities in double.
#include "dynamics_checks.hpp"
namespace mcmotion::test {
INSTANTIATE_TYPED_TEST_SUITE_P(Double, DynamicsIdentities, double);
}  // namespace mcmotion::test
