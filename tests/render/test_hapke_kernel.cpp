// The render loop's cosine-form Hapke kernel against the angle-form reference (hapke_model.hpp),
// which the other reflectance tests hold to ISIS truth, Chandrasekhar's H and the closed-form
// limits. The two are the same equations in different algebra (sin i = √(1 − μ0²) against
// sin(acos μ0), tan(g/2) = sin g/(1 + cos g) against tan(acos(cos g)/2), x√x against pow(x, 1.5)),
// so on the angles the renderer hands them they agree to the rounding of some fifty operations.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "opnavsim/constants.hpp"
#include "render/hapke_kernel.hpp"
#include "render/hapke_model.hpp"
#include "render/reflectance_models.hpp"

namespace opnavsim::render {
namespace {

using constants::kDegToRad;

struct Case {
  std::string label;
  HapkeParameters p;
};

// Every discrete form and every switch of the model, each at least once.
std::vector<Case> cases() {
  std::vector<Case> out;
  HapkeParameters p81 = HapkeParameters::version("hapke1981");
  p81.w = 0.4;
  out.push_back({"1981 lunar", p81});
  p81.phase_function = PhaseFunctionForm::kLunarAsPrinted;
  out.push_back({"1981 lunar as printed", p81});
  p81.phase_function = PhaseFunctionForm::kIsotropic;
  p81.b_s0 = 0.0;
  out.push_back({"1981 isotropic, no surge", p81});

  HapkeParameters p86 = HapkeParameters::version("hapke1986");
  p86.w = 0.3, p86.hg_xi = -0.3, p86.b_s0 = 1.0, p86.h_s = 0.05;
  p86.theta_bar_rad = 20 * kDegToRad;
  out.push_back({"1986 HG1 rough", p86});
  p86.phase_function = PhaseFunctionForm::kLegendre2;
  p86.legendre_b = 0.4, p86.legendre_c = 0.2;
  out.push_back({"1986 Legendre rough", p86});

  HapkeParameters p12 = HapkeParameters::version("hapke2012");
  p12.w = 0.39, p12.hg_b = 0.24, p12.hg_c = 0.33, p12.b_s0 = 1.7, p12.h_s = 0.067;
  p12.b_c0 = 0.5, p12.h_c = 0.02, p12.theta_bar_rad = 23.7 * kDegToRad, p12.porosity_phi = 0.3;
  out.push_back({"2012 full", p12});
  p12.theta_bar_rad = 0.0;
  out.push_back({"2012 smooth", p12});
  p12.theta_bar_rad = 45 * kDegToRad, p12.porosity_phi = 0.0, p12.b_c0 = 0.0, p12.hg_c = 1.4;
  out.push_back({"2012 very rough, K = 1, no CB, c > 1", p12});
  return out;
}

// (i, e, g) in radians: random lit, visible geometries plus the edges of the domain — normal
// incidence or emission (ψ undefined), zero phase, i = e, the principal plane on both sides
// (ψ = 0 and ψ = π), grazing angles.
std::vector<std::array<double, 3>> geometries() {
  std::vector<std::array<double, 3>> out;
  const double d = kDegToRad;
  for (const auto& a : std::vector<std::array<double, 3>>{{0, 0, 0},
                                                          {0, 40 * d, 40 * d},
                                                          {40 * d, 0, 40 * d},
                                                          {30 * d, 30 * d, 0},
                                                          {30 * d, 30 * d, 60 * d},
                                                          {30 * d, 50 * d, 20 * d},
                                                          {30 * d, 50 * d, 80 * d},
                                                          {89.9 * d, 10 * d, 85 * d},
                                                          {10 * d, 89.9 * d, 95 * d},
                                                          {89.5 * d, 89.5 * d, 178 * d},
                                                          {60 * d, 20 * d, 0.01 * d + 40 * d}})
    out.push_back(a);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  while (out.size() < 3000) {
    const double i = unit(rng) * 89.9 * d, e = unit(rng) * 89.9 * d;
    const double g = std::abs(i - e) + unit(rng) * (i + e - std::abs(i - e));
    out.push_back({i, e, g});
  }
  return out;
}

TEST(HapkeKernel, AgreesWithTheAngleFormReferenceEverywhere) {
  const auto gs = geometries();
  for (const Case& c : cases()) {
    const HapkeKernel kernel(c.p);
    double worst = 0.0;
    for (const auto& [i0, e0, g0] : gs) {
      const double mu0 = std::cos(i0), mu = std::cos(e0), cos_g = std::cos(g0);
      // The reference on exactly the angles the renderer's cosines stand for.
      const double reference =
          hapke_reflectance(c.p, std::acos(mu0), std::acos(mu), std::acos(cos_g));
      const double value = kernel(c.p.w, mu0, mu, cos_g);
      ASSERT_TRUE(std::isfinite(value)) << c.label << " at i " << i0 << " e " << e0 << " g " << g0;
      const double error = std::abs(value - reference) / std::max(std::abs(reference), 1e-300);
      if (reference == 0.0) {
        EXPECT_EQ(value, 0.0) << c.label;
      } else {
        worst = std::max(worst, error);
        EXPECT_LT(error, 1e-12) << c.label << " at i " << i0 << " e " << e0 << " g " << g0 << ": "
                                << value << " against " << reference;
      }
    }
    char text[32];
    std::snprintf(text, sizeof text, "%.2e", worst);
    RecordProperty(c.label, text);
  }
}

// Unlit or unseen points give exactly zero, as the ReflectanceModel interface requires.
TEST(HapkeKernel, IsZeroOffTheLitVisibleSide) {
  for (const Case& c : cases()) {
    const HapkeKernel kernel(c.p);
    EXPECT_EQ(kernel(c.p.w, 0.0, 0.5, 0.2), 0.0) << c.label;
    EXPECT_EQ(kernel(c.p.w, -0.3, 0.5, 0.2), 0.0) << c.label;
    EXPECT_EQ(kernel(c.p.w, 0.5, 0.0, 0.2), 0.0) << c.label;
    EXPECT_EQ(kernel(c.p.w, 0.5, -1e-9, 0.2), 0.0) << c.label;
  }
}

// The renderer's entry (lit_value, the map's scale on w) gives what the virtual interface gives,
// and that is the reference with the scaled w.
TEST(HapkeKernel, RendererEntryScalesWLikeTheInterface) {
  const Case full = cases()[5];
  const HapkeReflectance model("hapke2012", full.p);
  const PhotometricGeometry g = PhotometricGeometry::from_angles(0.5, 0.7, 0.4);
  for (const double scale : {0.5, 1.0, 1.3}) {
    HapkeParameters scaled = full.p;
    scaled.w = full.p.w * scale;
    const double reference = hapke_reflectance(scaled, g.i, g.e, g.g);
    EXPECT_NEAR(model.lit_value(g.cos_i, g.cos_e, g.cos_g, scale), reference, 1e-12 * reference);
    EXPECT_EQ(model.reflectance(g, scale), model.lit_value(g.cos_i, g.cos_e, g.cos_g, scale));
  }
}

}  // namespace
}  // namespace opnavsim::render
