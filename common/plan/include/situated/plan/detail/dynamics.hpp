// The search dynamics on the motor units (not an API): one step of the steepest descent with
// momentum (eq. 6) and of the chaotic steepest descent (eqs. 7-8). Header-only and
// allocation-free, like cascade.hpp.
#pragma once

#include "situated/plan/config.hpp"
#include "situated/plan/detail/cascade.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace situated::plan::detail {

// dE/dx_n as the dynamics use it: the cost gradient for n < tau; for n >= tau what PastTau says
// (returns false for a frozen unit); clamped to +-clip when clip > 0.
inline bool unit_gradient(Eigen::Index n, int tau, double grad_n, double x_n, PastTau past,
                          double mu, double temperature, double clip, double& g) {
  if (n < tau) {
    g = grad_n;
  } else if (past == PastTau::kNoForce) {
    // eq. (5): delta x_n = 0 for n >= tau
    g = 0.0;
  } else if (past == PastTau::kBinarise) {
    // the binarisation force alone: -mu dE_m/dx_n = mu (phi((x_n - 0.5)/T) - x_n)
    g = mu * binarisation_gradient(x_n, temperature);
  } else {
    return false;
  }
  if (clip > 0.0) g = std::clamp(g, -clip, clip);
  return true;
}

// eq. (6): Delta x_n(t+1) = eta delta x_n + alpha Delta x_n(t), delta x_n = -dE/dx_n (eq. 5);
// x_n(t+1) = x_n(t) + Delta x_n(t+1). grad is dE/dx at tau (0 past tau).
inline void sd_step(const SdConfig& cfg, double mu, double temperature, int tau,
                    const Eigen::Ref<const Eigen::VectorXd>& grad, Eigen::Ref<Eigen::VectorXd> x,
                    Eigen::Ref<Eigen::VectorXd> dx) {
  for (Eigen::Index n = 0; n < x.size(); ++n) {
    double g = 0.0;
    if (!unit_gradient(n, tau, grad(n), x(n), cfg.past_tau, mu, temperature, cfg.gradient_clip, g)) {
      dx(n) = 0.0;
      continue;
    }
    dx(n) = cfg.eta * (-g) + cfg.alpha * dx(n);
    x(n) += dx(n);
  }
}

// eq. (7): the resistance's linear coefficient at time t, d0 sin(omega t) + d1.
inline double csd_linear_resistance(const CsdConfig& cfg, double t) {
  return cfg.d0 * std::sin(cfg.omega * t) + cfg.d1;
}

// eq. (8), one time step dt for every motor unit:
//   m x_n'' + [d0 sin(omega t) + d1] x_n' + d2 x_n'^2 sgn(x_n') = -kappa dE/dx_n
// (the force scaled by kappa as in eq. 7; eq. 8 prints the gradient without it). grad is dE/dx at
// tau (0 past tau); v the velocities x_n'.
inline void csd_step(const CsdConfig& cfg, double mu, double temperature, double t, int tau,
                     const Eigen::Ref<const Eigen::VectorXd>& grad, Eigen::Ref<Eigen::VectorXd> x,
                     Eigen::Ref<Eigen::VectorXd> v) {
  const double b = csd_linear_resistance(cfg, t);
  for (Eigen::Index n = 0; n < x.size(); ++n) {
    double g = 0.0;
    if (!unit_gradient(n, tau, grad(n), x(n), cfg.past_tau, mu, temperature, cfg.gradient_clip, g)) {
      v(n) = 0.0;
      continue;
    }
    const double vn = v(n);
    // eq. (7): R(x', omega t) = [d0 sin(omega t) + d1] x' + d2 x'^2 sgn(x')
    const double r = b * vn + cfg.d2 * vn * std::abs(vn);
    // eq. (8): x'' = (-kappa dE/dx_n - R) / m
    const double a = (-cfg.kappa * g - r) / cfg.m;
    if (cfg.integrator == Integrator::kExplicitEuler) {
      x(n) += cfg.dt * vn;
      v(n) = vn + cfg.dt * a;
    } else {
      v(n) = vn + cfg.dt * a;
      x(n) += cfg.dt * v(n);
    }
  }
}

// Section 5.3: the cycle index of the stable phase at time t, floor((omega t - phase) / 2 pi);
// a program is sampled at the first iteration of each new index (omega t = phase mod 2 pi, with
// a tolerance of 1e-9 cycles for rounding: t = 100 with omega = 2 pi / 400 is on the phase).
inline long long stable_phase_cycle(const CsdConfig& cfg, double t) {
  const double cycles = (cfg.omega * t - cfg.stable_phase) / (2.0 * std::numbers::pi);
  return static_cast<long long>(std::floor(cycles + 1e-9));
}

}  // namespace situated::plan::detail
