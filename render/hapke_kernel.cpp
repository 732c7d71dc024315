#include "render/hapke_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace opnavsim::render {
namespace {

constexpr double kPi = hapke::kPi;

// √(1 − c²) for a cosine c in [−1, 1].
double sine_of(double c) {
  return std::sqrt(std::max(0.0, (1.0 - c) * (1.0 + c)));
}

// x^(−3/2) without pow.
double inverse_three_halves(double x) {
  return 1.0 / (x * std::sqrt(x));
}

}  // namespace

HapkeKernel::HapkeKernel(const HapkeParameters& parameters) : forms_(parameters) {
  rough_ = parameters.theta_bar_rad > 0.0;
  if (rough_) {
    tan_theta_ = std::tan(parameters.theta_bar_rad);
    chi_ = 1.0 / std::sqrt(1.0 + kPi * tan_theta_ * tan_theta_);
    e1_factor_ = 2.0 / (kPi * tan_theta_);
    e2_factor_ = 1.0 / (kPi * tan_theta_ * tan_theta_);
  }
  porosity_k_ = hapke::porosity_factor(parameters.porosity_phi);
  inv_k_ = 1.0 / porosity_k_;
  inv_h_s_ = 1.0 / parameters.h_s;
  inv_h_c_ = 1.0 / parameters.h_c;
  const double b = parameters.phase_function == PhaseFunctionForm::kHenyeyGreenstein1
                       ? parameters.hg_xi
                       : parameters.hg_b;
  hg_norm_ = 1.0 - b * b;
  hg_q_ = 1.0 + b * b;
  hg_2b_ = 2.0 * b;
}

double HapkeKernel::phase(double cos_g, double sin_g) const {
  switch (forms_.phase_function) {
    case PhaseFunctionForm::kIsotropic:
      return 1.0;
    case PhaseFunctionForm::kLunarAsPrinted:
    case PhaseFunctionForm::kLunar: {
      // [C10] eq 3.96 needs g itself, in (π − g) cos g.
      const double g = std::acos(cos_g);
      const double printed = (4.0 * kPi / 5.0) * ((sin_g + (kPi - g) * cos_g) / kPi +
                                                  (1.0 - cos_g) * (1.0 - cos_g) / 10.0);
      return forms_.phase_function == PhaseFunctionForm::kLunar ? printed / (61.0 * kPi / 150.0)
                                                                : printed;
    }
    case PhaseFunctionForm::kHenyeyGreenstein1:  // [H12] eq 6.7a
      return hg_norm_ * inverse_three_halves(hg_q_ + hg_2b_ * cos_g);
    case PhaseFunctionForm::kHenyeyGreenstein2: {  // [H12] eq 6.7b
      const double back = hg_norm_ * inverse_three_halves(hg_q_ - hg_2b_ * cos_g);
      const double forward = hg_norm_ * inverse_three_halves(hg_q_ + hg_2b_ * cos_g);
      return 0.5 * (1.0 + forms_.hg_c) * back + 0.5 * (1.0 - forms_.hg_c) * forward;
    }
    case PhaseFunctionForm::kLegendre2:
      return 1.0 + forms_.legendre_b * cos_g + forms_.legendre_c * (1.5 * cos_g * cos_g - 0.5);
  }
  return 1.0;
}

double HapkeKernel::shadow_hiding(double cos_g, double sin_g, double tan_half_g) const {
  if (forms_.b_s0 == 0.0) return 0.0;
  if (forms_.shadow_hiding_form == ShadowHidingForm::kHapke1986) {  // [H86] eq 11
    return forms_.b_s0 / (1.0 + tan_half_g * inv_h_s_);
  }
  // [C10] eq 3.97, κ = h / tan g, zero beyond g = 90°.
  if (cos_g <= 0.0) return 0.0;
  if (sin_g < 1e-12) return forms_.b_s0;
  const double kappa = forms_.h_s * cos_g / sin_g;
  const double e = std::exp(-kappa);
  return forms_.b_s0 * (1.0 - (3.0 - e) * (1.0 - e) / (2.0 * kappa));
}

double HapkeKernel::coherent_backscatter(double tan_half_g) const {
  if (forms_.b_c0 == 0.0) return 0.0;
  const double zeta = tan_half_g * inv_h_c_;  // [H02] eq 29
  const double ratio = zeta < 1e-8 ? 1.0 - 0.5 * zeta : (1.0 - std::exp(-zeta)) / zeta;
  return forms_.b_c0 * (1.0 + ratio) / (2.0 * (1.0 + zeta) * (1.0 + zeta));
}

double HapkeKernel::h_function(double x, double w, double gamma) const {
  if (forms_.h_function == HFunctionForm::kHapke1981) {  // [H81] eq 8
    return (1.0 + 2.0 * x) / (1.0 + 2.0 * gamma * x);
  }
  if (x <= 0.0) return 1.0;  // [H02] eq 13
  const double r0 = (1.0 - gamma) / (1.0 + gamma);
  return 1.0 / (1.0 - w * x * (r0 + 0.5 * (1.0 - 2.0 * r0 * x) * std::log((1.0 + x) / x)));
}

double HapkeKernel::operator()(double w, double mu0, double mu, double cos_g) const {
  if (mu0 <= 0.0 || mu <= 0.0) return 0.0;
  const double sin_i = sine_of(mu0), sin_e = sine_of(mu), sin_g = sine_of(cos_g);
  double mu0_e = mu0, mu_e = mu, shadowing = 1.0;
  if (rough_) {
    // The azimuth ψ between the planes of incidence and emission (0 where one is undefined).
    double cos_psi = 1.0, psi = 0.0;
    const double denominator = sin_i * sin_e;
    if (denominator >= 1e-12) {
      cos_psi = std::clamp((cos_g - mu0 * mu) / denominator, -1.0, 1.0);
      psi = std::acos(cos_psi);
    }
    // [H84] eqs 46–51 with cot y = μ/sin y; E1, E2 → 0 as y → 0.
    const auto e1 = [&](double cos_y, double sin_y) {
      return sin_y <= 1e-10 ? 0.0 : std::exp(-e1_factor_ * cos_y / sin_y);
    };
    const auto e2 = [&](double cos_y, double sin_y) {
      if (sin_y <= 1e-10) return 0.0;
      const double cot = cos_y / sin_y;
      return std::exp(-e2_factor_ * cot * cot);
    };
    const double e1_i = e1(mu0, sin_i), e1_e = e1(mu, sin_e);
    const double e2_i = e2(mu0, sin_i), e2_e = e2(mu, sin_e);
    const double eta_i = chi_ * (mu0 + sin_i * tan_theta_ * e2_i / (2.0 - e1_i));
    const double eta_e = chi_ * (mu + sin_e * tan_theta_ * e2_e / (2.0 - e1_e));
    const double s2 = 0.5 * (1.0 - cos_psi);  // sin²(ψ/2)
    // f(ψ) = exp(−2 tan(ψ/2)), tan(ψ/2) = √((1 − cos ψ)/(1 + cos ψ)); 0 at ψ = π.
    const double f =
        cos_psi <= -1.0 ? 0.0 : std::exp(-2.0 * std::sqrt((1.0 - cos_psi) / (1.0 + cos_psi)));
    const double weight = psi / kPi;
    if (mu0 >= mu) {  // i ≤ e
      const double d = 2.0 - e1_e - weight * e1_i;
      mu0_e = chi_ * (mu0 + sin_i * tan_theta_ * (cos_psi * e2_e + s2 * e2_i) / d);
      mu_e = chi_ * (mu + sin_e * tan_theta_ * (e2_e - s2 * e2_i) / d);
      shadowing = (mu_e / eta_e) * (mu0 / eta_i) * chi_ / (1.0 - f + f * chi_ * (mu0 / eta_i));
    } else {
      const double d = 2.0 - e1_i - weight * e1_e;
      mu0_e = chi_ * (mu0 + sin_i * tan_theta_ * (e2_i - s2 * e2_e) / d);
      mu_e = chi_ * (mu + sin_e * tan_theta_ * (cos_psi * e2_i + s2 * e2_e) / d);
      shadowing = (mu_e / eta_e) * (mu0 / eta_i) * chi_ / (1.0 - f + f * chi_ * (mu / eta_e));
    }
    if (mu0_e <= 0.0 || mu_e <= 0.0) return 0.0;
  }
  // tan(g/2) = sin g/(1 + cos g), infinite at g = π (where both surges vanish).
  const double tan_half_g =
      1.0 + cos_g > 0.0 ? sin_g / (1.0 + cos_g) : std::numeric_limits<double>::infinity();
  const double b_sh = shadow_hiding(cos_g, sin_g, tan_half_g);
  const double b_cb = coherent_backscatter(tan_half_g);
  const double gamma = std::sqrt(1.0 - w);
  const double multiple =
      h_function(mu0_e * inv_k_, w, gamma) * h_function(mu_e * inv_k_, w, gamma) - 1.0;
  // [H12] eq 12.55.
  return porosity_k_ * w / (4.0 * kPi) * mu0_e / (mu0_e + mu_e) *
         (phase(cos_g, sin_g) * (1.0 + b_sh) + multiple) * (1.0 + b_cb) * shadowing;
}

}  // namespace opnavsim::render
