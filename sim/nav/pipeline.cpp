#include "sim/nav/pipeline.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <string>

#include "opnavsim/error.hpp"
#include "sim/nav/consistency.hpp"

namespace opnavsim::nav {
namespace {

// printf-style text for a failure message (no std::format in GCC 12).
__attribute__((format(printf, 1, 2))) std::string formatText(const char* format, ...) {
  char text[256];
  std::va_list args;
  va_start(args, format);
  std::vsnprintf(text, sizeof text, format, args);
  va_end(args);
  return text;
}

}  // namespace

const char* toString(LimbMethod m) {
  switch (m) {
    case LimbMethod::kScan:
      return "scan";
    case LimbMethod::kGradient:
      return "gradient";
    case LimbMethod::kZernike:
      return "zernike";
  }
  return "?";
}

const char* toString(LimbFit f) {
  switch (f) {
    case LimbFit::kCircle:
      return "circle";
    case LimbFit::kEllipse:
      return "ellipse";
    case LimbFit::kCircleSigmoid:
      return "circle_sigmoid";
    case LimbFit::kEllipseSigmoid:
      return "ellipse_sigmoid";
    case LimbFit::kPhotometricPoints:
      return "photometric_points";
  }
  return "?";
}

const char* toString(OpnavMethod m) {
  return m == OpnavMethod::kChristianRobinson ? "christian_robinson" : "ellipse";
}

const char* toString(StarIdMode m) {
  switch (m) {
    case StarIdMode::kAuto:
      return "auto";
    case StarIdMode::kLostInSpace:
      return "lost_in_space";
    case StarIdMode::kTracking:
      return "tracking";
  }
  return "?";
}

void PipelineOptions::validate() const {
  appearance.validate();
  scan.validate();
  zernike.validate();
  sigmoid.validate();
  limb_profile.validate();
  if (!(max_circle_deviation_px >= 0.0) || !(limb_clip_sigma > 1.0))
    throw InputError(
        "PipelineOptions: max_circle_deviation_px must be >= 0 and limb_clip_sigma > 1");
  if (!(min_limb_fraction >= 0.0 && min_limb_fraction < 1.0))
    throw InputError("PipelineOptions: min_limb_fraction must be in [0, 1)");
  christian_robinson.validate();
  ellipse_opnav.validate();
  small_body.validate();
  star_detection.validate();
  star_id.validate();
  // The gradient options are validated once the prediction has filled them; the robust fit's
  // threshold may be 0 (= 0.05 p_r).
  RobustFitOptions r = robust;
  if (r.threshold_px == 0.0) r.threshold_px = 1.0;
  r.validate();
  if (!std::isfinite(star_magnitude_limit))
    throw InputError("PipelineOptions: star_magnitude_limit must be finite");
}

namespace {

using Clock = std::chrono::steady_clock;

class StageTimer {
 public:
  StageTimer(std::vector<StageTime>& times, std::string stage)
      : times_(times), stage_(std::move(stage)), start_(Clock::now()) {}
  ~StageTimer() {
    times_.push_back({stage_, std::chrono::duration<double>(Clock::now() - start_).count()});
  }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  std::vector<StageTime>& times_;
  std::string stage_;
  Clock::time_point start_;
};

Ellipse circleEllipse(const Circle& c) {
  return {c.center, c.radius, c.radius, 0.0};
}

// A fit made on measured (distorted) pixels, carried to the pinhole image: sample it, undistort
// the samples and refit the same kind of conic. Identity without distortion.
Ellipse toPinhole(const Camera& cam, const Ellipse& e, bool circle) {
  if (cam.distortion().is_zero()) return e;
  std::vector<Eigen::Vector2d> pts;
  for (int k = 0; k < 180; ++k)
    pts.push_back(ellipsePoint(e, 2.0 * std::numbers::pi * k / 180.0));
  const auto und = undistortPixels(cam, pts);
  if (circle) {
    const auto c = fitCircleTaubin(und);
    if (!c) throw InputError("navigation: the undistorted limb circle is degenerate");
    return circleEllipse(*c);
  }
  const auto out = fitEllipseHalirFlusser(und);
  if (!out) throw InputError("navigation: the undistorted limb ellipse is degenerate");
  return *out;
}

std::vector<Eigen::Vector2d> keepFlagged(std::span<const Eigen::Vector2d> pts,
                                         const std::vector<char>& keep) {
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (keep[i]) out.push_back(pts[i]);
  return out;
}

// Christian-Robinson with outlier rejection: points farther from the estimate's limb than
// clip_sigma robust sigmas (1.4826 MAD of the distances, pinhole px) are dropped, until none is.
PositionMeasurement christianRobinsonClipped(const Camera& cam, std::vector<Eigen::Vector2d>& pts,
                                             const Eigen::Matrix3d& R_cam_body,
                                             const TriaxialBody& body,
                                             const ChristianRobinsonOptions& o, double clip_sigma,
                                             std::optional<Ellipse>& limb) {
  const Eigen::Matrix3d A = R_cam_body * body.shapeMatrix() * R_cam_body.transpose();
  for (int round = 0;; ++round) {
    PositionMeasurement m = christianRobinson(cam, pts, R_cam_body, body, o);
    limb = conicToEllipse(predictedLimbConic(cam, m.r_cam, A));
    if (!limb) throw InputError("christianRobinson: the estimate's limb is not an ellipse");
    const auto und = undistortPixels(cam, pts);
    std::vector<double> d(und.size()), ad(und.size());
    for (std::size_t i = 0; i < und.size(); ++i)
      ad[i] = std::abs(d[i] = ellipseSignedDistance(*limb, und[i]));
    std::vector<double> sorted = ad;
    const auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
    std::nth_element(sorted.begin(), mid, sorted.end());
    const double cut = clip_sigma * 1.4826 * *mid;
    std::vector<Eigen::Vector2d> keep;
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (ad[i] <= cut) keep.push_back(pts[i]);
    if (keep.size() == pts.size() || keep.size() < 5 || round == 10) return m;
    pts = std::move(keep);
  }
}

}  // namespace

Eigen::Matrix<double, 5, 5> geometricFitCovariance(const Ellipse& e,
                                                   std::span<const Eigen::Vector2d> pts,
                                                   bool circle) {
  const int p = circle ? 3 : 5;
  const auto n = static_cast<Eigen::Index>(pts.size());
  if (n <= p) throw InputError("geometricFitCovariance: too few points");
  auto params = [&](const Eigen::VectorXd& q) {
    Ellipse x = e;
    x.center = {q(0), q(1)};
    x.a = q(2);
    x.b = circle ? q(2) : q(3);
    if (!circle) x.theta = q(4);
    return x;
  };
  Eigen::VectorXd q0(p);
  if (circle)
    q0 << e.center.x(), e.center.y(), e.a;
  else
    q0 << e.center.x(), e.center.y(), e.a, e.b, e.theta;
  Eigen::VectorXd d(n);
  for (Eigen::Index i = 0; i < n; ++i)
    d(i) = ellipseSignedDistance(e, pts[static_cast<std::size_t>(i)]);
  Eigen::VectorXd steps = Eigen::VectorXd::Constant(p, 1e-4);
  if (!circle) steps(4) = 1e-6;  // theta, rad
  const Eigen::MatrixXd j = orthogonalDistanceJacobian(params, q0, steps, pts);
  const double s2 = d.squaredNorm() / static_cast<double>(n - p);
  const Eigen::MatrixXd c = s2 * (j.transpose() * j).inverse();
  if (circle) return circleParameterCovariance(Eigen::Matrix3d(c));
  return Eigen::Matrix<double, 5, 5>(c);
}

Eigen::Vector3d priorFromImage(const cv::Mat& image, const Camera& cam, double radius_m) {
  if (image.empty() || image.channels() != 1)
    throw InputError("priorFromImage: the image must be non-empty and single-channel");
  cv::Mat img;
  image.convertTo(img, CV_64F);
  double mn = 0.0, mx = 0.0;
  cv::minMaxLoc(img, &mn, &mx);
  if (!(mx > mn)) throw InputError("priorFromImage: the image is blank");
  // A low threshold keeps dark terrain (oceans) in; the convex hull fills what it still misses.
  cv::Mat mask = img > mn + 0.1 * (mx - mn);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  int best = -1, area = 0;
  for (int i = 1; i < n; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) > area)
      best = i, area = stats.at<int>(i, cv::CC_STAT_AREA);
  if (best < 0) throw InputError("priorFromImage: no bright body in the image");
  std::vector<cv::Point> pts;
  cv::findNonZero(labels == best, pts);
  std::vector<cv::Point> hull;
  cv::convexHull(pts, hull);
  const cv::Moments mo = cv::moments(hull);
  const double hull_area = std::max(mo.m00, static_cast<double>(area));
  const double r_px = std::max(1.0, std::sqrt(hull_area / std::numbers::pi));
  const double f = meanFocalLength(cam);
  const double range = radius_m * std::sqrt(1.0 + (f / r_px) * (f / r_px));
  const Eigen::Vector2d c =
      mo.m00 > 0.0 ? Eigen::Vector2d(mo.m10 / mo.m00, mo.m01 / mo.m00)
                   : Eigen::Vector2d(centroids.at<double>(best, 0), centroids.at<double>(best, 1));
  return range * cam.ray(c);
}

NavigationResult runNavigation(const NavigationFrame& f, const PipelineOptions& o) {
  o.validate();
  f.body.validate();
  if (f.image.empty() || f.image.channels() != 1)
    throw InputError("navigation: the image must be non-empty and single-channel");
  if (f.image.cols != f.camera.width() || f.image.rows != f.camera.height())
    throw InputError("navigation: the image is " + std::to_string(f.image.cols) + "x" +
                     std::to_string(f.image.rows) + " px but the camera is " +
                     std::to_string(f.camera.width()) + "x" + std::to_string(f.camera.height()));
  NavigationResult res;
  cv::Mat img;
  f.image.convertTo(img, CV_64F);
  const Camera& cam = f.camera;
  const double mean_radius = (f.body.a + f.body.b + f.body.c) / 3.0;
  {
    StageTimer t(res.times, "appearance");
    res.appearance =
        predictAppearance(cam, f.prior_r_cam, mean_radius, f.sun_direction_cam, o.appearance);
  }
  const ExpectedAppearance& a = res.appearance;
  res.method = "none";
  if (a.status == AppearanceStatus::kTooSmall) {
    StageTimer t(res.times, "centre_of_brightness");
    res.method = "centre_of_brightness";
    const auto cob = centreOfBrightness(img, a.center_px, a.radius_px, a.phase_angle_rad,
                                        a.sun_direction_image, o.small_body);
    res.centre_of_brightness = cob;
    LineOfSightMeasurement los;
    los.los = cam.ray(cob.corrected);
    // Nominal: a tenth of the body's radius (or 0.1 px) across the line of sight.
    const double s = std::max(0.1, 0.1 * a.radius_px) / meanFocalLength(cam);
    los.P = s * s * (Eigen::Matrix3d::Identity() - los.los * los.los.transpose());
    res.line_of_sight = los;
  } else if (a.status != AppearanceStatus::kOk) {
    res.failure = a.reason;
  } else {
    res.method = "limb";
    res.fit = o.fit;
    res.opnav = o.opnav;
    try {
      // The limb the prior predicts (pinhole pixels): the circle test, the ESF-LS axis ratio and
      // the arc fraction are all taken against it.
      const Eigen::Matrix3d body_shape_cam =
          f.R_cam_body * f.body.shapeMatrix() * f.R_cam_body.transpose();
      const std::optional<Ellipse> prior_limb =
          conicToEllipse(predictedLimbConic(cam, f.prior_r_cam, body_shape_cam));
      {
        // A limb far from a circle (oblate body, off axis) defeats a circle fit.
        if (prior_limb) res.predicted_circle_deviation_px = prior_limb->a - prior_limb->b;
        const bool circle_fit = o.fit == LimbFit::kCircle || o.fit == LimbFit::kCircleSigmoid;
        if (circle_fit && o.max_circle_deviation_px > 0.0 &&
            res.predicted_circle_deviation_px > o.max_circle_deviation_px) {
          res.fit = LimbFit::kPhotometricPoints;
          res.opnav = OpnavMethod::kChristianRobinson;
        }
      }
      // --- Limb extraction (measured pixels). ---
      std::vector<Eigen::Vector2d> points;
      std::optional<Ellipse> initial;  // measured pixels
      {
        StageTimer t(res.times, std::string("limb_") + toString(o.limb_method));
        GradientLimbOptions g = o.gradient;
        g.expected_radius_px = a.radius_px;
        g.illumination_px = a.illumination_px;
        g.sun_direction_image = a.sun_direction_image;
        if (o.limb_method == LimbMethod::kGradient || o.limb_method == LimbMethod::kZernike) {
          const auto r = o.limb_method == LimbMethod::kGradient
                             ? extractLimbGradient(img, g)
                             : extractLimbZernike(img, g, o.zernike);
          points = r.limb;
          if (r.circle) initial = circleEllipse(*r.circle);
        } else {
          Eigen::Vector2d sun = a.sun_direction_image;
          LimbScanOptions s = o.scan;
          if (!(sun.norm() > 0.0)) sun = Eigen::Vector2d(-1.0, 0.0);  // full phase: any side
          const auto r = extractLimbScan(img, sun, s);
          points = r.limb;
          initial = r.ellipse;
        }
      }
      if (points.size() < 5 || !initial) throw InputError("no limb found");
      // --- Fit (pinhole pixels). ---
      std::optional<Eigen::Matrix<double, 5, 5>> cov;
      std::vector<Eigen::Vector2d> used = points;
      {
        StageTimer t(res.times, std::string("fit_") + toString(res.fit));
        const auto und = undistortPixels(cam, points);
        RobustFitOptions ro = o.robust;
        if (ro.threshold_px == 0.0) ro.threshold_px = std::max(1.0, 0.05 * a.radius_px);
        if (res.fit == LimbFit::kPhotometricPoints) {
          LimbProfileOptions lp = o.limb_profile;
          if (!lp.limb_reflectance) lp.limb_reflectance = o.sigmoid.limb_reflectance;
          const Circle coarse{initial->center, 0.5 * (initial->a + initial->b)};
          used.clear();
          for (const auto& p :
               refineLimbPhotometric(img, cam, points, coarse, f.sun_direction_cam, lp))
            used.push_back(p.point);
          if (used.size() < 6) throw InputError("too few photometric limb points");
          const auto und_used = undistortPixels(cam, used);
          const auto e = fitEllipseHalirFlusser(und_used);
          if (!e) throw InputError("ellipse fit on the photometric limb points failed");
          // Christian-Robinson replaces this ellipse; the ellipse method needs its ML form.
          res.limb_ellipse =
              res.opnav == OpnavMethod::kEllipse ? refineEllipseGeometric(*e, und_used) : *e;
          cov = geometricFitCovariance(*res.limb_ellipse, und_used, false);
        } else if (o.fit == LimbFit::kCircle) {
          const auto c = robustFitCircle(und, ro);
          if (!c) throw InputError("circle fit failed");
          res.limb_ellipse = circleEllipse(c->circle);
          used = keepFlagged(points, c->inlier);
          cov = geometricFitCovariance(*res.limb_ellipse, keepFlagged(und, c->inlier), true);
        } else if (o.fit == LimbFit::kEllipse) {
          const auto e = robustFitEllipse(und, ro);
          if (!e) throw InputError("ellipse fit failed");
          // The consensus set's maximum-likelihood ellipse, which its covariance describes.
          const auto inliers = keepFlagged(und, e->inlier);
          res.limb_ellipse = refineEllipseGeometric(e->ellipse, inliers);
          used = keepFlagged(points, e->inlier);
          cov = geometricFitCovariance(*res.limb_ellipse, inliers, false);
        } else {
          SigmoidFitOptions so = o.sigmoid;
          // A distorted frame is fitted with the limb model in pinhole coordinates.
          const bool distorted = !cam.distortion().is_zero();
          if (distorted) so.pixel_coordinates = pinholeCoordinateMap(cam);
          const Ellipse init = toPinhole(cam, *initial, o.fit == LimbFit::kCircleSigmoid);
          // The photometric limb in perspective (sigmoid_fit.hpp): the onboard Sun direction in
          // the camera frame and the pinhole camera.
          if (o.photometric_limb && o.fit == LimbFit::kCircleSigmoid && a.phase_angle_rad > 0.0) {
            so.sun_direction_cam = f.sun_direction_cam.normalized();
            so.perspective_inverse_k = inverseK(cam);
          }
          SigmoidFitResult s;
          if (o.fit == LimbFit::kCircleSigmoid) {
            s = fitCircleSigmoid(img, Circle{init.center, 0.5 * (init.a + init.b)}, und, so);
            if (!s.converged) throw InputError("CSF-LS did not converge");
            res.limb_ellipse = s.ellipse;
            cov = circleParameterCovariance(Eigen::Matrix3d(s.covariance));
          } else {
            // Axis ratio from the limb the prior predicts.
            const double rho = prior_limb ? prior_limb->b / prior_limb->a : 1.0;
            s = fitEllipseSigmoid(img, init, rho, und, so);
            if (!s.converged) throw InputError("ESF-LS did not converge");
            res.limb_ellipse = s.ellipse;
            Eigen::Matrix<double, 5, 4> tm = Eigen::Matrix<double, 5, 4>::Zero();
            tm(0, 0) = tm(1, 1) = tm(2, 2) = tm(4, 3) = 1.0;
            tm(3, 2) = rho;
            cov = Eigen::Matrix<double, 5, 5>(tm * s.covariance * tm.transpose());
          }
          // Christian-Robinson uses the extracted points that agree with the grey-level fit.
          std::vector<char> keep(und.size());
          for (std::size_t i = 0; i < und.size(); ++i)
            keep[i] = std::abs(ellipseSignedDistance(*res.limb_ellipse, und[i])) < ro.threshold_px;
          used = keepFlagged(points, keep);
        }
      }
      res.limb_points = used;
      // Around the limb the prior predicts: an ellipse fitted to a short arc can be any size.
      res.limb_fraction = ellipseArcFraction(prior_limb ? *prior_limb : *res.limb_ellipse,
                                             undistortPixels(cam, used));
      // A five-parameter ellipse whose centre and axes the limb points alone determine.
      const bool free_ellipse =
          res.fit == LimbFit::kEllipse ||
          (res.fit == LimbFit::kPhotometricPoints && res.opnav == OpnavMethod::kEllipse);
      if (free_ellipse && res.limb_fraction < o.min_limb_fraction)
        throw InputError(formatText(
            "limb arc spans %.0f%% of the predicted limb; an ellipse centroid needs > %.0f%% "
            "(Christian 2010 §4.7.2)",
            100.0 * res.limb_fraction, 100.0 * o.min_limb_fraction));
      // --- Horizon OPNAV. ---
      {
        StageTimer t(res.times, std::string("opnav_") + toString(res.opnav));
        if (res.opnav == OpnavMethod::kChristianRobinson &&
            res.fit == LimbFit::kPhotometricPoints) {
          res.position =
              christianRobinsonClipped(cam, used, f.R_cam_body, f.body, o.christian_robinson,
                                       o.limb_clip_sigma, res.limb_ellipse);
          res.limb_points = used;
        } else if (res.opnav == OpnavMethod::kChristianRobinson) {
          res.position = christianRobinson(cam, used, f.R_cam_body, f.body, o.christian_robinson);
        } else {
          const double gate = o.ellipse_opnav.shape_gate_probability;
          EllipseOpnavOptions eo = o.ellipse_opnav;
          eo.shape_test = free_ellipse && gate < 1.0;  // a circle is an image by construction
          res.position = horizonFromEllipse(cam, *res.limb_ellipse, f.R_cam_body, f.body, cov, eo);
          const auto& m = *res.position;
          if (free_ellipse && gate < 1.0 && m.shape_dof > 0 &&
              m.shape_chi2 > chiSquaredQuantile(m.shape_dof, gate))
            throw InputError(formatText(
                "limb ellipse is not an image of the body: range spread %.3g km over the limb, "
                "chi2 %.3g (dof %d) above the %g gate (Christian 2010 §4.7.2)",
                1e-3 * m.range_spread_m, m.shape_chi2, m.shape_dof, gate));
        }
        if (f.R_cam_icrf) res.position_icrf = toIcrf(*res.position, f.R_cam_icrf->transpose());
      }
    } catch (const InputError& e) {
      res.position.reset();
      res.position_icrf.reset();
      res.failure = e.what();
    }
  }
  // --- Stars. ---
  if (o.stars && !f.catalog.empty()) {
    std::vector<StarDetection> det;
    {
      StageTimer t(res.times, "star_detection");
      det = detectStars(img, o.star_detection);
    }
    res.star_detections = static_cast<int>(det.size());
    StageTimer t(res.times, "star_identification");
    const bool tracking = o.star_id_mode == StarIdMode::kTracking ||
                          (o.star_id_mode == StarIdMode::kAuto && f.R_cam_icrf);
    if (tracking) {
      if (!f.R_cam_icrf)
        throw InputError("navigation: tracking star ID needs an attitude estimate");
      auto r = identifyTracking(cam, det, f.catalog, *f.R_cam_icrf, o.star_id);
      if (r.matches.size() >= 3) res.stars = std::move(r);
    } else if (det.size() >= 4) {
      const double diag =
          2.0 * std::atan(0.5 * std::hypot(cam.width(), cam.height()) / meanFocalLength(cam));
      const StarPairIndex index(f.catalog, diag);
      res.stars = identifyLostInSpace(cam, det, index, o.star_id);
    }
  }
  return res;
}

}  // namespace opnavsim::nav
