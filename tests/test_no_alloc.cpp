// No heap allocation inside the algorithms once Data is built. Two detectors: a counting global
// operator new (std containers, strings) and Eigen's own run-time check, which Eigen's aligned_malloc
// consults (Eigen does not go through operator new); its assertion is turned into an exception here.
#include <stdexcept>
struct EigenAssertion : std::runtime_error {
  using std::runtime_error::runtime_error;
};
#define EIGEN_RUNTIME_NO_MALLOC
#define eigen_assert(x) \
  if (!(x)) throw EigenAssertion(#x)
#include <atomic>
#include <cstdlib>
#include <new>

#include "test_utils.hpp"

// malloc/free pairs below are deliberate: this file replaces the global allocator.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t al) {
  ++g_allocations;
  const std::size_t a = static_cast<std::size_t>(al);
  if (void* p = std::aligned_alloc(a, (n + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t al) { return operator new(n, al); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

using namespace mcmotion;

template <typename S>
long allocations_of_all_algorithms(const ModelTpl<S>& model) {
  DataTpl<S> data(model);
  std::mt19937 rng(1);
  const Eigen::Matrix<S, Eigen::Dynamic, 1> q = test::random_vector(model.nv(), rng).template cast<S>(),
                                            v = test::random_vector(model.nv(), rng).template cast<S>(),
                                            a = test::random_vector(model.nv(), rng).template cast<S>();
  std::vector<ForceTpl<S>> fext(model.nbodies(), ForceTpl<S>::Zero());
  Eigen::Matrix<S, 6, Eigen::Dynamic> J(6, model.nv());
  RneaDerivativesTpl<S> rd(model);
  const int f = model.nframes() - 1;
  const long before = g_allocations.load();
  Eigen::internal::set_is_malloc_allowed(false);
  struct Restore {
    ~Restore() { Eigen::internal::set_is_malloc_allowed(true); }
  } restore;
  forward_kinematics(model, data, q);
  forward_kinematics(model, data, q, v);
  forward_kinematics(model, data, q, v, a);
  update_frame_placements(model, data);
  frame_placement(model, data, f);
  frame_velocity(model, data, f, ReferenceFrame::LocalWorldAligned);
  frame_acceleration(model, data, f, ReferenceFrame::World);
  frame_classical_acceleration(model, data, f);
  frame_jdot_v(model, data, f, ReferenceFrame::LocalWorldAligned);
  compute_joint_jacobians(model, data, q);
  frame_jacobian(model, data, f, ReferenceFrame::Local, J);
  compute_frame_jacobian(model, data, q, f, ReferenceFrame::World, J);
  rnea(model, data, q, v, a);
  rnea(model, data, q, v, a, fext);
  rnea_and_jacobians(model, data, q, v, a);
  nonlinear_effects(model, data, q, v);
  compute_generalized_gravity(model, data, q);
  crba(model, data, q);
  compute_rnea_derivatives(model, data, q, v, a, rd);
  center_of_mass(model, data, q);
  center_of_mass(model, data, q, v);
  jacobian_center_of_mass(model, data, q);
  return g_allocations.load() - before;
}

TEST(NoAllocation, AlgorithmsDoNotAllocateInDouble) {
  const Model model = test::human38();
  EXPECT_EQ(allocations_of_all_algorithms(model), 0);
  EXPECT_EQ(allocations_of_all_algorithms(sample_models::all_joints_tree(1, 5)), 0);
}

TEST(NoAllocation, AlgorithmsDoNotAllocateInJet) {
  EXPECT_EQ(allocations_of_all_algorithms(test::human38().cast<test::Jet8>()), 0);
}

TEST(NoAllocation, TheCounterWorks) {
  const long before = g_allocations.load();
  void* p = ::operator new(64);  // a direct call cannot be elided, unlike a new-expression
  ::operator delete(p);
  EXPECT_EQ(g_allocations.load() - before, 1);
  Eigen::internal::set_is_malloc_allowed(false);
  EXPECT_THROW(Eigen::VectorXd::Random(100).eval(), EigenAssertion);
  Eigen::internal::set_is_malloc_allowed(true);
}
