#pragma once
// Hapke's reflectance for the render loop: the model of hapke_model.hpp evaluated in plain double
// from the three cosines the ray caster already has (μ0 = n·s, μ = n·o, cos g = s·o), with every
// constant of the parameter set computed once. The scalar-generic hapke_reflectance() stays the
// reference (and the derivative path); this is the same algebra rewritten to avoid round trips
// through the angles: tan i = sin i / μ0 with sin i = √(1 − μ0²), tan(g/2) = sin g/(1 + cos g),
// sin²(ψ/2) = (1 − cos ψ)/2, and x^1.5 = x√x in the Henyey–Greenstein lobes. Per lit sample
// hapke2012 with roughness costs six exp, two log, one acos (ψ itself, for the ψ/π weight of
// [H84] eqs 49–50) and square roots, where the angle form spent about thirty transcendentals.

#include "render/hapke_model.hpp"

namespace opnavsim::render {

class HapkeKernel {
 public:
  explicit HapkeKernel(const HapkeParameters& parameters);

  // r (sr⁻¹) for single-scattering albedo w (the parameter set's w times a map's scale, < 1) and
  // the cosines of incidence, emission and phase; zero where μ0 ≤ 0 or μ ≤ 0. Agrees with
  // hapke_reflectance(parameters with this w, acos μ0, acos μ, acos cos g) to rounding.
  double operator()(double w, double mu0, double mu, double cos_g) const;

 private:
  double phase(double cos_g, double sin_g) const;
  double shadow_hiding(double cos_g, double sin_g, double tan_half_g) const;
  double coherent_backscatter(double tan_half_g) const;
  double h_function(double x, double w, double gamma) const;  // γ = √(1 − w)

  HapkeParameters forms_;
  // Roughness [H84]: tan θ̄, χ(θ̄) and the E1, E2 exponent factors 2/(π tan θ̄), 1/(π tan² θ̄).
  bool rough_ = false;
  double tan_theta_ = 0.0, chi_ = 1.0, e1_factor_ = 0.0, e2_factor_ = 0.0;
  double porosity_k_ = 1.0, inv_k_ = 1.0;  // [H08] eq 19 and its inverse
  double inv_h_s_ = 0.0, inv_h_c_ = 0.0;
  double hg_norm_ = 0.0, hg_q_ = 0.0, hg_2b_ = 0.0;  // 1 − b², 1 + b², 2b (or ξ for one term)
};

}  // namespace opnavsim::render
