#include "render/reflectance_models.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <set>

#include "opnavsim/constants.hpp"
#include "opnavsim/error.hpp"

namespace opnavsim::render {

using constants::kDegToRad;
using constants::kPi;
using constants::kRadToDeg;

namespace {

void check_unit_interval(std::string_view model, std::string_view key, double value) {
  if (!(value >= 0.0 && value <= 1.0)) {
    throw InputError(std::string(model) + ": " + std::string(key) + " must be in [0, 1], got " +
                     std::to_string(value));
  }
}

void reset(ReflectanceDerivatives* d, std::size_t n) {
  if (d == nullptr) return;
  d->dr_di = d->dr_de = d->dr_dg = 0.0;
  d->dr_dparameters.assign(n, 0.0);
}

void check_count(std::string_view model, const std::vector<double>& values, std::size_t n) {
  if (values.size() != n) {
    throw InputError(std::string(model) + ": expected " + std::to_string(n) +
                     " parameter(s), got " + std::to_string(values.size()));
  }
}

}  // namespace

// --- Lunar-Lambert ----------------------------------------------------------------------------

LunarLambertReflectance::LunarLambertReflectance(double albedo, LForm form,
                                                 std::vector<std::pair<double, double>> table)
    : albedo_(albedo), form_(form), table_(std::move(table)) {
  check_unit_interval("lunar_lambert", "albedo", albedo);
  if (form_ == LForm::kTable) {
    if (table_.size() < 2) throw InputError("lunar_lambert: an L(g) table needs two or more rows");
    for (std::size_t k = 1; k < table_.size(); ++k) {
      if (!(table_[k].first > table_[k - 1].first)) {
        throw InputError("lunar_lambert: L(g) table phases must increase (row " +
                         std::to_string(k + 1) + ")");
      }
    }
  }
}

std::pair<double, double> LunarLambertReflectance::limb_weight(double g) const {
  switch (form_) {
    case LForm::kExponential: {
      const double l = std::exp(-g / (60.0 * kDegToRad));
      return {l, -l / (60.0 * kDegToRad)};
    }
    case LForm::kMcEwenCubic: {
      const double d = g * kRadToDeg;
      const double l = 1.0 - 0.019 * d + 0.000242 * d * d - 0.00000146 * d * d * d;
      const double dl = (-0.019 + 2 * 0.000242 * d - 3 * 0.00000146 * d * d) * kRadToDeg;
      return {l, dl};
    }
    case LForm::kTable: {
      const auto upper = std::upper_bound(table_.begin(), table_.end(), g,
                                          [](double x, const auto& row) { return x < row.first; });
      const auto hi = std::clamp(upper, table_.begin() + 1, table_.end() - 1);
      const auto lo = hi - 1;
      const double slope = (hi->second - lo->second) / (hi->first - lo->first);
      return {lo->second + slope * (g - lo->first), slope};
    }
  }
  return {1.0, 0.0};
}

double LunarLambertReflectance::reflectance(const PhotometricGeometry& geometry,
                                            double albedo_scale, ReflectanceDerivatives* d) const {
  reset(d, 1);
  const double mu0 = geometry.cos_i, mu = geometry.cos_e;
  if (mu0 <= 0.0 || mu <= 0.0) return 0.0;
  const double a = albedo_ * albedo_scale / kPi;
  const auto [l, dl] = limb_weight(geometry.g);
  const double sum = mu0 + mu;
  const double f = mu0 / sum;
  const double bracket = 2.0 * l * f + (1.0 - l) * mu0;
  if (d != nullptr) {
    d->dr_di = -a * (2.0 * l * mu / (sum * sum) + (1.0 - l)) * std::sin(geometry.i);
    d->dr_de = a * 2.0 * l * mu0 / (sum * sum) * std::sin(geometry.e);
    d->dr_dg = a * (2.0 * f - mu0) * dl;
    d->dr_dparameters[0] = albedo_scale / kPi * bracket;
  }
  return a * bracket;
}

std::unique_ptr<ReflectanceModel> LunarLambertReflectance::with_parameters(
    const std::vector<double>& values) const {
  check_count("lunar_lambert", values, 1);
  return std::make_unique<LunarLambertReflectance>(values[0], form_, table_);
}

// --- Minnaert ---------------------------------------------------------------------------------

MinnaertReflectance::MinnaertReflectance(double albedo, double k) : albedo_(albedo), k_(k) {
  check_unit_interval("minnaert", "albedo", albedo);
  // Below k = 1/2 the hemispherical integral of μ^(k−1) μ dμ still converges, but the limb
  // brightness μ^(k−1) diverges; physical fits lie in [0.5, 1.5].
  if (!(k >= 0.5 && k <= 2.0)) {
    throw InputError("minnaert: k must be in [0.5, 2], got " + std::to_string(k));
  }
}

double MinnaertReflectance::reflectance(const PhotometricGeometry& geometry, double albedo_scale,
                                        ReflectanceDerivatives* d) const {
  reset(d, 2);
  const double mu0 = geometry.cos_i, mu = geometry.cos_e;
  if (mu0 <= 0.0 || mu <= 0.0) return 0.0;
  const double a = albedo_ * albedo_scale / kPi;
  const double p0 = std::pow(mu0, k_), p1 = std::pow(mu, k_ - 1.0);
  const double r = a * p0 * p1;
  if (d != nullptr) {
    d->dr_di = -a * k_ * std::pow(mu0, k_ - 1.0) * p1 * std::sin(geometry.i);
    d->dr_de = -a * p0 * (k_ - 1.0) * std::pow(mu, k_ - 2.0) * std::sin(geometry.e);
    d->dr_dparameters[0] = albedo_scale / kPi * p0 * p1;
    d->dr_dparameters[1] = r * (std::log(mu0) + std::log(mu));
  }
  return r;
}

std::unique_ptr<ReflectanceModel> MinnaertReflectance::with_parameters(
    const std::vector<double>& values) const {
  check_count("minnaert", values, 2);
  return std::make_unique<MinnaertReflectance>(values[0], values[1]);
}

// --- Lommel–Seeliger with an exponential phase term --------------------------------------------

ExponentialLommelSeeligerReflectance::ExponentialLommelSeeligerReflectance(double a_ls, double beta,
                                                                           double gamma,
                                                                           double delta)
    : a_ls_(a_ls), beta_(beta), gamma_(gamma), delta_(delta) {
  if (!(a_ls >= 0.0 && a_ls <= 1.0)) {
    throw InputError("lommel_seeliger_exponential: a_ls must be in [0, 1], got " +
                     std::to_string(a_ls));
  }
  for (const auto& [key, value] : {std::pair{"beta", beta}, {"gamma", gamma}, {"delta", delta}}) {
    if (!std::isfinite(value)) {
      throw InputError(std::string("lommel_seeliger_exponential: ") + key + " must be finite");
    }
  }
}

double ExponentialLommelSeeligerReflectance::reflectance(const PhotometricGeometry& geometry,
                                                         double albedo_scale,
                                                         ReflectanceDerivatives* d) const {
  reset(d, 4);
  const double mu0 = geometry.cos_i, mu = geometry.cos_e;
  if (mu0 <= 0.0 || mu <= 0.0) return 0.0;
  const double deg = geometry.g * kRadToDeg;
  const double phase = std::exp(deg * (beta_ + deg * (gamma_ + deg * delta_)));
  const double sum = mu0 + mu;
  const double a = a_ls_ * albedo_scale;
  const double r = a * phase * mu0 / sum;
  if (d != nullptr) {
    d->dr_di = -a * phase * mu / (sum * sum) * std::sin(geometry.i);
    d->dr_de = a * phase * mu0 / (sum * sum) * std::sin(geometry.e);
    d->dr_dg = r * (beta_ + deg * (2.0 * gamma_ + 3.0 * delta_ * deg)) * kRadToDeg;
    d->dr_dparameters = {albedo_scale * phase * mu0 / sum, r * deg, r * deg * deg,
                         r * deg * deg * deg};
  }
  return r;
}

std::unique_ptr<ReflectanceModel> ExponentialLommelSeeligerReflectance::with_parameters(
    const std::vector<double>& values) const {
  check_count("lommel_seeliger_exponential", values, 4);
  return std::make_unique<ExponentialLommelSeeligerReflectance>(values[0], values[1], values[2],
                                                                values[3]);
}

// --- Hapke ------------------------------------------------------------------------------------

HapkeReflectance::HapkeReflectance(std::string version, HapkeParameters parameters)
    : version_(std::move(version)), parameters_(parameters), kernel_(parameters) {
  parameters_.validate();
}

double HapkeReflectance::reflectance(const PhotometricGeometry& geometry, double albedo_scale,
                                     ReflectanceDerivatives* d) const {
  reset(d, HapkeParameters::parameter_names().size());
  if (geometry.cos_i <= 0.0 || geometry.cos_e <= 0.0) return 0.0;
  if (d == nullptr) return lit_value(geometry.cos_i, geometry.cos_e, geometry.cos_g, albedo_scale);
  HapkeParameters p = parameters_;
  p.w = scaled_w(albedo_scale);
  const HapkeDerivatives h = hapke_reflectance_derivatives(p, geometry.i, geometry.e, geometry.g);
  d->dr_di = h.dr_di, d->dr_de = h.dr_de, d->dr_dg = h.dr_dg;
  d->dr_dparameters = h.dr_dparameters;
  // The model's own w is the parameter: dr/dw_model = dr/dw · scale (while below the clamp).
  d->dr_dparameters[0] *= p.w < kMaxW ? albedo_scale : 0.0;
  return h.r;
}

std::unique_ptr<ReflectanceModel> HapkeReflectance::with_parameters(
    const std::vector<double>& values) const {
  return std::make_unique<HapkeReflectance>(version_, parameters_.with_parameter_values(values));
}

// --- Factory ----------------------------------------------------------------------------------

namespace {

class SpecReader {
 public:
  explicit SpecReader(const ReflectanceSpec& spec) : spec_(spec) {}

  double number(const std::string& key, std::optional<double> fallback = std::nullopt) {
    used_.insert(key);
    if (auto it = spec_.numbers.find(key); it != spec_.numbers.end()) return it->second;
    if (fallback) return *fallback;
    throw InputError("reflectance model " + spec_.model + ": missing key '" + key + "'");
  }
  std::string word(const std::string& key, const std::string& fallback) {
    used_.insert(key);
    if (auto it = spec_.words.find(key); it != spec_.words.end()) return it->second;
    return fallback;
  }
  // Any key the model did not ask for is a mistake (a typo, or a key of another model).
  void finish() const {
    for (const auto& [key, value] : spec_.numbers)
      complain_if_unused(key);
    for (const auto& [key, value] : spec_.words)
      complain_if_unused(key);
  }

 private:
  void complain_if_unused(const std::string& key) const {
    if (!used_.contains(key)) {
      throw InputError("reflectance model " + spec_.model + ": unknown key '" + key + "'");
    }
  }
  const ReflectanceSpec& spec_;
  std::set<std::string> used_;
};

}  // namespace

std::string known_reflectance_models() {
  return "lambert, lommel_seeliger, lommel_seeliger_exponential, lunar_lambert, minnaert, "
         "hapke1981, hapke1986, hapke2012";
}

std::shared_ptr<const ReflectanceModel> make_reflectance(const ReflectanceSpec& spec) {
  SpecReader in(spec);
  std::shared_ptr<const ReflectanceModel> model;
  if (spec.model == "lambert") {
    model = std::make_shared<LambertReflectance>(in.number("albedo"));
  } else if (spec.model == "lommel_seeliger") {
    model = std::make_shared<LommelSeeligerReflectance>(in.number("w"));
  } else if (spec.model == "minnaert") {
    model = std::make_shared<MinnaertReflectance>(in.number("albedo"), in.number("k"));
  } else if (spec.model == "lommel_seeliger_exponential") {
    model = std::make_shared<ExponentialLommelSeeligerReflectance>(
        in.number("a_ls"), in.number("beta"), in.number("gamma"), in.number("delta"));
  } else if (spec.model == "lunar_lambert") {
    const std::string form = in.word("l_form", "exponential");
    LunarLambertReflectance::LForm l;
    if (form == "exponential") {
      l = LunarLambertReflectance::LForm::kExponential;
    } else if (form == "mcewen_cubic") {
      l = LunarLambertReflectance::LForm::kMcEwenCubic;
    } else if (form == "table") {
      l = LunarLambertReflectance::LForm::kTable;
    } else {
      throw InputError("lunar_lambert: l_form '" + form +
                       "' (known: exponential, mcewen_cubic, table)");
    }
    // The table as keys l_at_<phase in degrees>: L (e.g. McEwen 1991's tabulated L(g)).
    std::vector<std::pair<double, double>> table;
    for (const auto& [key, value] : spec.numbers) {
      if (!key.starts_with("l_at_")) continue;
      const std::string degrees = key.substr(5);
      char* end = nullptr;
      const double g = std::strtod(degrees.c_str(), &end);
      if (degrees.empty() || *end != '\0' || !(g >= 0.0 && g <= 180.0)) {
        throw InputError("lunar_lambert: key '" + key +
                         "' is not l_at_<phase in degrees, 0 to 180>");
      }
      if (l != LunarLambertReflectance::LForm::kTable) {
        throw InputError("lunar_lambert: key '" + key + "' needs l_form: table");
      }
      in.number(key);
      table.emplace_back(g * kDegToRad, value);
    }
    std::sort(table.begin(), table.end());
    model = std::make_shared<LunarLambertReflectance>(in.number("albedo"), l, table);
  } else if (spec.model == "hapke1981" || spec.model == "hapke1986" || spec.model == "hapke2012") {
    HapkeParameters p = HapkeParameters::version(spec.model);
    p.w = in.number("w");
    p.b_s0 = in.number("b_s0", p.b_s0);
    p.h_s = in.number("h_s", p.h_s);
    if (spec.model == "hapke1981") {
      const std::string phase = in.word("phase", "lunar");
      if (phase == "lunar") {
        p.phase_function = PhaseFunctionForm::kLunar;
      } else if (phase == "lunar_as_printed") {
        p.phase_function = PhaseFunctionForm::kLunarAsPrinted;
      } else if (phase == "isotropic") {
        p.phase_function = PhaseFunctionForm::kIsotropic;
      } else {
        throw InputError("hapke1981: phase '" + phase +
                         "' (known: lunar, lunar_as_printed, isotropic)");
      }
    } else {
      p.theta_bar_rad = in.number("theta_bar_deg", 0.0) * kDegToRad;
    }
    if (spec.model == "hapke1986") {
      const std::string phase = in.word("phase", "henyey_greenstein_1");
      if (phase == "henyey_greenstein_1") {
        p.hg_xi = in.number("hg_xi", 0.0);
      } else if (phase == "henyey_greenstein_2") {
        p.phase_function = PhaseFunctionForm::kHenyeyGreenstein2;
        p.hg_b = in.number("b");
        p.hg_c = in.number("c");
      } else if (phase == "legendre") {
        p.phase_function = PhaseFunctionForm::kLegendre2;
        p.legendre_b = in.number("legendre_b");
        p.legendre_c = in.number("legendre_c");
      } else {
        throw InputError("hapke1986: phase '" + phase +
                         "' (known: henyey_greenstein_1, henyey_greenstein_2, legendre)");
      }
      // Hapke (1986) tabulates the surge amplitude as S(0) = B0 w p(0) (his eq 20); some
      // published sets give S(0), others B0.
      if (spec.numbers.contains("s0")) {
        if (spec.numbers.contains("b_s0")) {
          throw InputError("hapke1986: give either 's0' or 'b_s0', not both");
        }
        const double p0 = p.phase_function_value(0.0);
        if (!(p.w > 0.0 && p0 > 0.0)) {
          throw InputError("hapke1986: 's0' needs w > 0 and p(0) > 0 to give B0 = S(0)/(w p(0))");
        }
        p.b_s0 = in.number("s0") / (p.w * p0);
      }
    }
    if (spec.model == "hapke2012") {
      p.hg_b = in.number("b");
      p.hg_c = in.number("c");
      p.b_c0 = in.number("b_c0", 0.0);
      p.h_c = in.number("h_c", p.h_c);
      p.porosity_phi = in.number("porosity_phi", 0.0);
    }
    model = std::make_shared<HapkeReflectance>(spec.model, p);
  } else {
    throw InputError("unknown reflectance model '" + spec.model +
                     "' (known: " + known_reflectance_models() + ")");
  }
  in.finish();
  return model;
}

}  // namespace opnavsim::render
