// The training loop allocates nothing per iteration: the kernel and the descent run with Eigen's
// run-time allocation check armed. This executable links no other code built with Eigen,
// because EIGEN_RUNTIME_NO_MALLOC changes Eigen's inline functions.
// Eigen's checks are eigen_assert()s, compiled out under NDEBUG: this one stays on in Release.
#include <cstdio>
#include <cstdlib>
#define eigen_assert(x)                                              \
  do {                                                               \
    if (!(x)) {                                                      \
      std::fprintf(stderr, "eigen_assert failed: %s\n", #x);         \
      std::abort();                                                  \
    }                                                                \
  } while (false)
#define EIGEN_RUNTIME_NO_MALLOC
#include "fsm_env.hpp"

#include "situated/rnn/detail/bptt.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace situated::rnn {
namespace {

std::vector<detail::WindowPlan> plan_for(int samples, int length, int actual) {
  std::vector<detail::WindowPlan> plan;
  for (int s = 0; s + 2 <= samples; s += length) {
    const int len = std::min(length, samples - s);
    plan.push_back(detail::WindowPlan{s, len, std::min(actual, len - 1)});
  }
  return plan;
}

template <typename Kernel, typename S>
void run_without_allocation(Kernel& kernel, bool random_c0) {
  using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;
  Vec z = Vec::Constant(kernel.param_count() + kernel.c_units() * kernel.windows(), S(0.1));
  detail::DescentSettings settings;
  settings.iterations = 50;
  settings.learning_rate = 0.1;
  settings.momentum = 0.9;
  settings.clip_norm = 1.0;
  settings.report_every = 10;
  settings.random_c0 = random_c0;
  Rng rng(1);
  // descend() allocates its gradient and momentum vectors before the loop; the check is armed
  // from the first report (iteration 0) on, so iterations 1..49 run under it.
  int reports = 0;
  const int steps = detail::descend<S>(kernel, z, settings, rng, [&](int, double) {
    Eigen::internal::set_is_malloc_allowed(false);
    ++reports;
  });
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(steps, 50);
  EXPECT_EQ(reports, 5);
  EXPECT_TRUE(z.allFinite());
}

TEST(RnnNoAlloc, IterationLoopDoesNotAllocate) {
  const test::FsmEnv env = test::make_fsm(6, 5, 7);
  Rng walk_rng(11);
  const Dataset data = test::walk(env, 193, 0, walk_rng);
  const Sizes paper{5, 4, 12};
  {
    detail::Bptt<float, 5, 4, 12> kernel(paper, data, plan_for(193, 15, 1));
    run_without_allocation<decltype(kernel), float>(kernel, false);
  }
  {
    detail::Bptt<float> kernel(paper, data, plan_for(193, 17, 10));
    run_without_allocation<decltype(kernel), float>(kernel, true);
  }
  {
    detail::Bptt<double, 5, 4, 12> kernel(paper, data, plan_for(193, 15, 14));
    run_without_allocation<decltype(kernel), double>(kernel, false);
  }
}

}  // namespace
}  // namespace situated::rnn
