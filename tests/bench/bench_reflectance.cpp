// Reflectance evaluations per second for each model, and the cost of Hapke with roughness in a
// full render (1024², 16 samples per pixel, shadow rays) against Lommel–Seeliger, in one run.
// Goal (issue 5): the Hapke render takes at most 2× the Lommel–Seeliger one. And the cosine-form
// Hapke kernel against the angle-form reference it replaced in the render loop.
//
//   bench_reflectance --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <random>

#include "opnavsim/constants.hpp"
#include "render/ray_caster.hpp"
#include "render/reflectance_models.hpp"

namespace {

using namespace opnavsim::render;
using opnavsim::constants::kDegToRad;

std::shared_ptr<const ReflectanceModel> model(int which) {
  switch (which) {
    case 0:
      return make_reflectance({"lambert", {{"albedo", 0.3}}, {}});
    case 1:
      return make_reflectance({"lommel_seeliger", {{"w", 0.3}}, {}});
    case 2:
      return make_reflectance({"lunar_lambert", {{"albedo", 0.3}}, {}});
    case 3:
      return make_reflectance({"minnaert", {{"albedo", 0.3}, {"k", 0.8}}, {}});
    case 4:
      return make_reflectance({"hapke1981", {{"w", 0.4}, {"b_s0", 1.0}, {"h_s", 0.6}}, {}});
    case 5:
      return make_reflectance(
          {"hapke1986", {{"w", 0.4}, {"hg_xi", -0.3}, {"b_s0", 1.0}, {"theta_bar_deg", 20}}, {}});
    case 6:
      return make_reflectance(
          {"lommel_seeliger_exponential",
           {{"a_ls", 0.027}, {"beta", -3.395e-2}, {"gamma", 2.577e-4}, {"delta", -1.579e-6}},
           {}});
    default:
      return make_reflectance({"hapke2012",
                               {{"w", 0.39},
                                {"b", 0.24},
                                {"c", 0.33},
                                {"b_s0", 1.7},
                                {"h_s", 0.067},
                                {"b_c0", 0.5},
                                {"h_c", 0.02},
                                {"theta_bar_deg", 23.7},
                                {"porosity_phi", 0.3}},
                               {}});
  }
}

std::vector<PhotometricGeometry> geometries() {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<PhotometricGeometry> out;
  while (out.size() < 4096) {
    const double i = unit(rng) * 85 * kDegToRad, e = unit(rng) * 85 * kDegToRad;
    const double g = std::abs(i - e) + unit(rng) * (i + e - std::abs(i - e));
    out.push_back(PhotometricGeometry::from_angles(i, e, g));
  }
  return out;
}

void evaluations(benchmark::State& state) {
  const auto m = model(static_cast<int>(state.range(0)));
  const auto gs = geometries();
  const bool with_derivatives = state.range(1) != 0;
  double sink = 0.0;
  ReflectanceDerivatives d;
  for (auto _ : state) {
    for (const auto& g : gs)
      sink += m->reflectance(g, 1.0, with_derivatives ? &d : nullptr);
  }
  benchmark::DoNotOptimize(sink);
  state.SetLabel(std::string(m->name()) + (with_derivatives ? " +derivatives" : ""));
  state.counters["evals/s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * gs.size()), benchmark::Counter::kIsRate);
}

// The angle-form reference hapke_reflectance() (what reflectance() called before the render
// loop's cosine-form HapkeKernel), on the same geometries as evaluations/7: the kernel's speed-up
// is the ratio of the two in one run.
void hapke2012_reference_form(benchmark::State& state) {
  const auto m = std::dynamic_pointer_cast<const HapkeReflectance>(model(7));
  const HapkeParameters& p = m->hapke_parameters();
  const auto gs = geometries();
  double sink = 0.0;
  for (auto _ : state) {
    for (const auto& g : gs)
      sink += hapke_reflectance(p, g.i, g.e, g.g);
  }
  benchmark::DoNotOptimize(sink);
  state.counters["evals/s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * gs.size()), benchmark::Counter::kIsRate);
}

// The Moon filling most of a 1024² frame at 60° phase.
void render_moon(benchmark::State& state) {
  Scene scene;
  const double radius = 1737.4e3, range = 5.0 * radius;
  const Eigen::Vector3d body(0.0, 0.0, range);
  const double alpha = 60 * kDegToRad;
  scene.sun.position_cam_m =
      body + kAstronomicalUnit_m * Eigen::Vector3d(-std::sin(alpha), 0.0, -std::cos(alpha));
  Body b;
  b.name = "moon";
  b.position_cam_m = body;
  b.shape = Ellipsoid{Eigen::Vector3d::Constant(radius)};
  b.reflectance = model(static_cast<int>(state.range(0)));
  scene.bodies.push_back(b);
  const RayCaster caster(scene);
  const CameraModel camera = CameraModel::from_fov(26 * kDegToRad, 1024, 1024, 13.3e-6);
  RenderOptions options;
  options.samples_per_axis = 4;
  for (auto _ : state)
    benchmark::DoNotOptimize(caster.render(camera, options));
  state.SetLabel(std::string(b.reflectance->name()));
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(evaluations)->ArgsProduct({{0, 1, 2, 3, 4, 5, 6, 7}, {0, 1}});
BENCHMARK(hapke2012_reference_form);
BENCHMARK(render_moon)->Arg(1)->Arg(7)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

BENCHMARK_MAIN();
