// Helpers shared by the planner tests.
#pragma once

#include "situated/core/random.hpp"
#include "situated/plan/types.hpp"
#include "situated/rnn/model.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace situated::plan::test {

// Unoptimised builds (Debug, the sanitizer build) run rnn::train ~100x slower than Release: the
// tests that train a model run in Release only, and long searches get fewer iterations there.
#ifdef NDEBUG
inline constexpr bool kOptimisedBuild = true;
#else
inline constexpr bool kOptimisedBuild = false;
#endif
inline int scaled(int iterations) { return kOptimisedBuild ? iterations : iterations / 4; }

// p0, c0 and the goal uniform in [0.1, 0.9] (the range of the project's sensory units).
inline Problem random_problem(const rnn::Sizes& sizes, Rng& rng) {
  Problem p{Eigen::VectorXd(sizes.p), Eigen::VectorXd(sizes.c), Eigen::VectorXd(sizes.p), Eigen::VectorXd()};
  for (Eigen::Index i = 0; i < sizes.p; ++i) p.p0(i) = rng.uniform(0.1, 0.9);
  for (Eigen::Index i = 0; i < sizes.c; ++i) p.c0(i) = rng.uniform(0.1, 0.9);
  for (Eigen::Index i = 0; i < sizes.p; ++i) p.goal(i) = rng.uniform(0.1, 0.9);
  return p;
}

// f() throws std::invalid_argument whose message contains `field`.
template <typename F>
void expect_throw_naming(F&& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no exception, expected one naming " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << "message: " << e.what();
  } catch (...) {
    ADD_FAILURE() << "not std::invalid_argument, expected one naming " << field;
  }
}

}  // namespace situated::plan::test
