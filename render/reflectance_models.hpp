#pragma once
// The reflectance models beyond Lambert and Lommel–Seeliger, behind the renderer's
// ReflectanceModel interface: lunar-Lambert (McEwen), Minnaert and the Hapke family. And a
// factory that builds any model from its name and named parameters, which the scenario loader
// feeds from YAML (`reflectance: {model: hapke2012, w: ..., ...}`).

#include <algorithm>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "render/hapke_kernel.hpp"
#include "render/hapke_model.hpp"
#include "render/reflectance.hpp"

namespace opnavsim::render {

// Lunar-Lambert, r = (A/π)[2 L(g) μ0/(μ0 + μ) + (1 − L(g)) μ0] (McEwen 1991, Icarus 92, 298).
// L(g) is exp(−g/60°), McEwen's cubic 1 − 0.019 g + 2.42e-4 g² − 1.46e-6 g³ (g in degrees; the
// form of USGS ISIS's LunarLambertMcEwen, McEwen 1996, LPSC 27, 841), or a table of (g, L).
class LunarLambertReflectance final : public ReflectanceModel {
 public:
  enum class LForm { kExponential, kMcEwenCubic, kTable };
  // `table` holds (phase in rad, L) pairs, strictly increasing in phase, for LForm::kTable.
  LunarLambertReflectance(double albedo, LForm form,
                          std::vector<std::pair<double, double>> table = {});
  std::string_view name() const override { return "lunar_lambert"; }
  double reflectance(const PhotometricGeometry& geometry, double albedo_scale = 1.0,
                     ReflectanceDerivatives* derivatives = nullptr) const override;
  std::vector<std::string> parameter_names() const override { return {"albedo"}; }
  std::vector<double> parameters() const override { return {albedo_}; }
  std::unique_ptr<ReflectanceModel> with_parameters(
      const std::vector<double>& values) const override;
  // L(g) and dL/dg.
  std::pair<double, double> limb_weight(double g) const;

 private:
  double albedo_;
  LForm form_;
  std::vector<std::pair<double, double>> table_;
};

// Minnaert, r = (A/π) μ0^k μ^(k−1) (Minnaert 1941, ApJ 93, 403).
class MinnaertReflectance final : public ReflectanceModel {
 public:
  MinnaertReflectance(double albedo, double k);
  std::string_view name() const override { return "minnaert"; }
  double reflectance(const PhotometricGeometry& geometry, double albedo_scale = 1.0,
                     ReflectanceDerivatives* derivatives = nullptr) const override;
  std::vector<std::string> parameter_names() const override { return {"albedo", "k"}; }
  std::vector<double> parameters() const override { return {albedo_, k_}; }
  std::unique_ptr<ReflectanceModel> with_parameters(
      const std::vector<double>& values) const override;

 private:
  double albedo_, k_;
};

// Lommel–Seeliger disc with an exponential-polynomial phase term, the empirical law fitted to
// OSIRIS-REx images of Bennu (Golish et al. 2021, Icarus 357, 113724):
//   r = A_LS exp(β α + γ α² + δ α³) μ0/(μ0 + μ),   α the phase angle in degrees,
// i.e. the radiance factor I/F = π r = π A_LS exp(…) μ0/(μ0 + μ). An albedo map scales A_LS.
class ExponentialLommelSeeligerReflectance final : public ReflectanceModel {
 public:
  ExponentialLommelSeeligerReflectance(double a_ls, double beta, double gamma, double delta);
  std::string_view name() const override { return "lommel_seeliger_exponential"; }
  double reflectance(const PhotometricGeometry& geometry, double albedo_scale = 1.0,
                     ReflectanceDerivatives* derivatives = nullptr) const override;
  std::vector<std::string> parameter_names() const override {
    return {"a_ls", "beta", "gamma", "delta"};
  }
  std::vector<double> parameters() const override { return {a_ls_, beta_, gamma_, delta_}; }
  std::unique_ptr<ReflectanceModel> with_parameters(
      const std::vector<double>& values) const override;

 private:
  double a_ls_, beta_, gamma_, delta_;
};

// Hapke 1981 / 1986 / 2012 (hapke_model.hpp). An albedo map scales w, kept below 1.
class HapkeReflectance final : public ReflectanceModel {
 public:
  HapkeReflectance(std::string version, HapkeParameters parameters);
  std::string_view name() const override { return version_; }
  double reflectance(const PhotometricGeometry& geometry, double albedo_scale = 1.0,
                     ReflectanceDerivatives* derivatives = nullptr) const override;
  std::vector<std::string> parameter_names() const override {
    return HapkeParameters::parameter_names();
  }
  std::vector<double> parameters() const override { return parameters_.parameter_values(); }
  std::unique_ptr<ReflectanceModel> with_parameters(
      const std::vector<double>& values) const override;
  const HapkeParameters& hapke_parameters() const { return parameters_; }
  // r on the lit, visible side (μ0 > 0, μ > 0) from the three cosines alone, what reflectance()
  // returns there; non-virtual for the renderer's per-sample loop (no angles, no allocation).
  double lit_value(double mu0, double mu, double cos_g, double albedo_scale) const {
    return kernel_(scaled_w(albedo_scale), mu0, mu, cos_g);
  }

 private:
  // The map scales w; w must stay below 1 (the H-functions need √(1 − w)).
  static constexpr double kMaxW = 0.999999;
  double scaled_w(double albedo_scale) const {
    return std::min(parameters_.w * albedo_scale, kMaxW);
  }

  std::string version_;
  HapkeParameters parameters_;
  HapkeKernel kernel_;
};

// A model by name with named parameters, as a scenario gives it. Angles are in degrees in keys
// ending in _deg. Known models and keys:
//   lambert: albedo            lommel_seeliger: w          minnaert: albedo, k
//   lunar_lambert: albedo; word l_form: exponential (default) | mcewen_cubic | table, the
//                  table as keys l_at_<phase in degrees> (two or more)
//   lommel_seeliger_exponential: a_ls, beta, gamma, delta (per degree, degree², degree³)
//   hapke1981: w, b_s0, h_s; word phase: lunar (default) | lunar_as_printed | isotropic
//   hapke1986: w, b_s0 (or s0 = B0 w p(0)), h_s, theta_bar_deg; word phase:
//              henyey_greenstein_1 (default; hg_xi) | henyey_greenstein_2 (b, c) |
//              legendre (legendre_b, legendre_c)
//   hapke2012: w, b, c, b_s0, h_s, b_c0, h_c, theta_bar_deg, porosity_phi
// Throws InputError naming an unknown model, an unknown or missing key, or a value out of range.
struct ReflectanceSpec {
  std::string model;
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> words;
};
std::shared_ptr<const ReflectanceModel> make_reflectance(const ReflectanceSpec& spec);

// "lambert, lommel_seeliger, ..." for messages.
std::string known_reflectance_models();

}  // namespace opnavsim::render
