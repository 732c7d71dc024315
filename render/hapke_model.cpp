#include "render/hapke_model.hpp"

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <unsupported/Eigen/AutoDiff>

#include "opnavsim/constants.hpp"
#include "opnavsim/error.hpp"

namespace opnavsim::render {
namespace {

enum Index { kW, kXi, kB, kC, kBs0, kHs, kBc0, kHc, kThetaBar, kPhi, kLb, kLc, kCount };

const std::vector<std::string> kNames = {
    "w",    "hg_xi", "hg_b",          "hg_c",         "b_s0",       "h_s",
    "b_c0", "h_c",   "theta_bar_rad", "porosity_phi", "legendre_b", "legendre_c"};

}  // namespace

HapkeParameters HapkeParameters::version(std::string_view name) {
  HapkeParameters p;
  if (name == "hapke1981") {
    p.h_function = HFunctionForm::kHapke1981;
    p.phase_function = PhaseFunctionForm::kLunar;
    p.shadow_hiding_form = ShadowHidingForm::kHapke1963;
    p.b_s0 = 1.0;
    p.h_s = 0.6;  // Christian 2010 §3.9: h = 0.4–0.8 for the Moon
  } else if (name == "hapke1986") {
    p.h_function = HFunctionForm::kHapke1981;
    p.phase_function = PhaseFunctionForm::kHenyeyGreenstein1;
    p.shadow_hiding_form = ShadowHidingForm::kHapke1986;
  } else if (name == "hapke2012") {
    p.h_function = HFunctionForm::kHapke2002;
    p.phase_function = PhaseFunctionForm::kHenyeyGreenstein2;
    p.shadow_hiding_form = ShadowHidingForm::kHapke1986;
  } else {
    throw InputError("unknown Hapke version '" + std::string(name) +
                     "' (known: hapke1981, hapke1986, hapke2012)");
  }
  return p;
}

const std::vector<std::string>& HapkeParameters::parameter_names() {
  return kNames;
}

std::vector<double> HapkeParameters::parameter_values() const {
  return {w,    hg_xi, hg_b,          hg_c,         b_s0,       h_s,
          b_c0, h_c,   theta_bar_rad, porosity_phi, legendre_b, legendre_c};
}

HapkeParameters HapkeParameters::with_parameter_values(const std::vector<double>& v) const {
  if (v.size() != kCount) {
    throw InputError("Hapke model takes " + std::to_string(kCount) + " parameters, got " +
                     std::to_string(v.size()));
  }
  HapkeParameters p = *this;
  p.w = v[kW], p.hg_xi = v[kXi], p.hg_b = v[kB], p.hg_c = v[kC], p.b_s0 = v[kBs0];
  p.h_s = v[kHs], p.b_c0 = v[kBc0], p.h_c = v[kHc], p.theta_bar_rad = v[kThetaBar];
  p.porosity_phi = v[kPhi], p.legendre_b = v[kLb], p.legendre_c = v[kLc];
  p.validate();
  return p;
}

void HapkeParameters::validate() const {
  const auto require = [](bool ok, const char* name, double value, const char* domain) {
    if (!ok) {
      throw InputError(std::string("Hapke parameter ") + name + " = " + std::to_string(value) +
                       " is outside " + domain);
    }
  };
  require(w >= 0.0 && w < 1.0, "w", w, "[0, 1)");
  require(hg_xi > -1.0 && hg_xi < 1.0, "hg_xi", hg_xi, "(-1, 1)");
  require(hg_b >= 0.0 && hg_b < 1.0, "hg_b", hg_b, "[0, 1)");
  require(std::isfinite(hg_c), "hg_c", hg_c, "the finite numbers");
  require(std::isfinite(legendre_b), "legendre_b", legendre_b, "the finite numbers");
  require(std::isfinite(legendre_c), "legendre_c", legendre_c, "the finite numbers");
  // Both two-term forms are monotonic or quadratic in cos g: p ≥ 0 everywhere if it is at
  // cos g = ±1 and, for the Legendre form, at the parabola's vertex.
  if (phase_function == PhaseFunctionForm::kHenyeyGreenstein2 ||
      phase_function == PhaseFunctionForm::kLegendre2) {
    std::vector<double> cosines = {-1.0, 1.0};
    if (phase_function == PhaseFunctionForm::kLegendre2 && legendre_c > 0.0) {
      const double vertex = -legendre_b / (3.0 * legendre_c);
      if (std::abs(vertex) < 1.0) cosines.push_back(vertex);
    }
    for (double x : cosines) {
      const double value = phase_function_value(std::acos(x));
      if (!(value >= 0.0)) {
        throw InputError(
            "Hapke phase function is negative (" + std::to_string(value) + ") at phase " +
            std::to_string(std::acos(x) / constants::kDegToRad) + "°: check its coefficients (" +
            (phase_function == PhaseFunctionForm::kLegendre2
                 ? "legendre_b = " + std::to_string(legendre_b) +
                       ", legendre_c = " + std::to_string(legendre_c)
                 : "hg_b = " + std::to_string(hg_b) + ", hg_c = " + std::to_string(hg_c)) +
            ")");
      }
    }
  }
  require(b_s0 >= 0.0, "b_s0", b_s0, "[0, ∞)");
  require(h_s > 0.0, "h_s", h_s, "(0, ∞)");
  require(b_c0 >= 0.0, "b_c0", b_c0, "[0, ∞)");
  require(h_c > 0.0, "h_c", h_c, "(0, ∞)");
  require(theta_bar_rad >= 0.0 && theta_bar_rad < 60.0 * constants::kDegToRad, "theta_bar_rad",
          theta_bar_rad, "[0°, 60°)");
  // K diverges where 1.209 φ^(2/3) reaches 1, at φ ≈ 0.752 ([H08]).
  require(porosity_phi >= 0.0 && porosity_phi < 0.75, "porosity_phi", porosity_phi, "[0, 0.75)");
}

double HapkeParameters::phase_function_value(double g) const {
  switch (phase_function) {
    case PhaseFunctionForm::kIsotropic:
      return 1.0;
    case PhaseFunctionForm::kLunarAsPrinted:
      return hapke::lunar_phase_function_as_printed(g);
    case PhaseFunctionForm::kLunar:
      return hapke::lunar_phase_function(g);
    case PhaseFunctionForm::kHenyeyGreenstein1:
      return hapke::henyey_greenstein_1(g, hg_xi);
    case PhaseFunctionForm::kHenyeyGreenstein2:
      return hapke::henyey_greenstein_2(g, hg_b, hg_c);
    case PhaseFunctionForm::kLegendre2:
      return hapke::legendre_2(g, legendre_b, legendre_c);
  }
  return 1.0;
}

template <class T>
T hapke_reflectance(const HapkeParameters& forms, std::span<const T> p, const T& i, const T& e,
                    const T& g) {
  using std::cos;
  const T zero = T(T(0.0) * (i + e + g));
  if (cos(i) <= 0.0 || cos(e) <= 0.0) return zero;
  const T& w = p[kW];
  const T psi = hapke::azimuth_from_angles(i, e, g);
  const hapke::RoughSurface<T> rough = hapke::rough_surface(i, e, psi, p[kThetaBar]);
  if (rough.mu0_e <= 0.0 || rough.mu_e <= 0.0) return zero;
  const T k = hapke::porosity_factor(p[kPhi]);

  T phase = T(T(1.0) + 0.0 * g);
  switch (forms.phase_function) {
    case PhaseFunctionForm::kIsotropic:
      phase = T(T(1.0) + 0.0 * g);
      break;
    case PhaseFunctionForm::kLunarAsPrinted:
      phase = hapke::lunar_phase_function_as_printed(g);
      break;
    case PhaseFunctionForm::kLunar:
      phase = hapke::lunar_phase_function(g);
      break;
    case PhaseFunctionForm::kHenyeyGreenstein1:
      phase = hapke::henyey_greenstein_1(g, p[kXi]);
      break;
    case PhaseFunctionForm::kHenyeyGreenstein2:
      phase = hapke::henyey_greenstein_2(g, p[kB], p[kC]);
      break;
    case PhaseFunctionForm::kLegendre2:
      phase = hapke::legendre_2(g, p[kLb], p[kLc]);
      break;
  }
  const T b_sh = forms.shadow_hiding_form == ShadowHidingForm::kHapke1963
                     ? T(hapke::shadow_hiding_1963(g, p[kBs0], p[kHs]))
                     : T(hapke::shadow_hiding(g, p[kBs0], p[kHs]));
  const T b_cb = hapke::coherent_backscatter(g, p[kBc0], p[kHc]);
  const auto h = [&](const T& x) -> T {
    if (forms.h_function == HFunctionForm::kHapke1981) return hapke::h_function_1981(x, w);
    return hapke::h_function_2002(x, w);
  };
  const T multiple = h(rough.mu0_e / k) * h(rough.mu_e / k) - 1.0;
  return k * w / (4.0 * hapke::kPi) * rough.mu0_e / (rough.mu0_e + rough.mu_e) *
         (phase * (1.0 + b_sh) + multiple) * (1.0 + b_cb) * rough.shadowing;
}

double hapke_reflectance(const HapkeParameters& parameters, double i, double e, double g) {
  // The render path: the parameters on the stack, no allocation.
  const std::array<double, kCount> p = {parameters.w,
                                        parameters.hg_xi,
                                        parameters.hg_b,
                                        parameters.hg_c,
                                        parameters.b_s0,
                                        parameters.h_s,
                                        parameters.b_c0,
                                        parameters.h_c,
                                        parameters.theta_bar_rad,
                                        parameters.porosity_phi,
                                        parameters.legendre_b,
                                        parameters.legendre_c};
  return hapke_reflectance<double>(parameters, std::span<const double>(p), i, e, g);
}

HapkeDerivatives hapke_reflectance_derivatives(const HapkeParameters& parameters, double i,
                                               double e, double g) {
  // Fixed-size derivative vectors: no heap allocation per operation (2.3× faster than VectorXd).
  constexpr int n = 3 + kCount;
  using Gradient = Eigen::Matrix<double, n, 1>;
  using Scalar = Eigen::AutoDiffScalar<Gradient>;
  const auto seed = [](double value, int index) { return Scalar(value, Gradient::Unit(index)); };
  const std::vector<double> values = parameters.parameter_values();
  std::vector<Scalar> p;
  p.reserve(kCount);
  for (int k = 0; k < kCount; ++k)
    p.push_back(seed(values[static_cast<std::size_t>(k)], 3 + k));
  const Scalar r = hapke_reflectance<Scalar>(parameters, std::span<const Scalar>(p), seed(i, 0),
                                             seed(e, 1), seed(g, 2));
  HapkeDerivatives out;
  out.r = r.value();
  const Gradient d = r.derivatives();
  out.dr_di = d[0], out.dr_de = d[1], out.dr_dg = d[2];
  out.dr_dparameters.assign(d.data() + 3, d.data() + n);
  return out;
}

template double hapke_reflectance<double>(const HapkeParameters&, std::span<const double>,
                                          const double&, const double&, const double&);

}  // namespace opnavsim::render
