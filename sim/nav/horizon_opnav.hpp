#pragma once
// Horizon-based OPNAV: from limb points or a fitted limb ellipse to the position of the body
// relative to the camera, with covariance.
//   - christianRobinson: the non-iterative method for a triaxial ellipsoid. The shape matrix is
//     Cholesky-factored, A = B^T B with B = Q R_body_cam, Q = diag(1/a, 1/b, 1/c), which maps the
//     body to a unit sphere; the limb rays s'_i = B s_i / |B s_i| then satisfy s'_i^T n = 1 with
//     n = r' / sqrt(r'^T r' - 1), solved by weighted least squares (plain, total via SVD, or
//     bias-corrected; see CrSolver), and
//     r = R_cam_body Q^-1 n / sqrt(n^T n - 1). Its covariance is analytic: first-order propagation
//     of isotropic pixel noise through s'_i, the normal equations and the n -> r map.
//   - horizonFromEllipse: the seed's method (Christian 2010 §4.7, Appendix C): range from the
//     limb directions (Eq 4.85) and the iterative correction from the ellipse centre to the
//     direction of the body centre (Eqs 4.88-4.93); covariance by propagating the ellipse
//     parameters' covariance through the whole map (central differences).
// Output in the camera frame; toIcrf rotates it (and adds attitude error if given). Range-only and
// line-of-sight-only measurements are derived from the position and its covariance.

#include <Eigen/Core>
#include <optional>
#include <span>

#include "sim/nav/camera.hpp"
#include "sim/nav/conic_fit.hpp"

namespace opnavsim::nav {

struct TriaxialBody {
  double a = 0.0, b = 0.0, c = 0.0;  // semi-axes along the body's principal axes, m
  void validate() const;
  Eigen::Matrix3d shapeMatrix() const;  // diag(1/a^2, 1/b^2, 1/c^2)
};

struct PositionMeasurement {
  Eigen::Vector3d r_cam = Eigen::Vector3d::Zero();  // camera -> body centre, camera frame, m
  Eigen::Matrix3d P_cam = Eigen::Matrix3d::Zero();  // m^2
  int points_used = 0;
  int iterations = 0;           // horizonFromEllipse only
  double range_spread_m = 0.0;  // horizonFromEllipse: std of Eq 4.85 over the limb (validity)
  // horizonFromEllipse with a covariance: Christian's sigma~_rho validity test (§4.7.2) made a
  // chi^2 test. The per-sample ranges rho_i - mean(rho) vanish when the ellipse is the image of
  // the body; their covariance from the ellipse's gives shape_chi2 ~ chi^2(shape_dof) when it is
  // (dof 2 for a five-parameter ellipse fit: five parameters, three of position).
  double shape_chi2 = 0.0;
  int shape_dof = 0;
};

struct InertialPosition {
  Eigen::Vector3d r_icrf = Eigen::Vector3d::Zero();
  Eigen::Matrix3d P_icrf = Eigen::Matrix3d::Zero();
};

struct RangeMeasurement {
  double range_m = 0.0;
  double sigma_m = 0.0;
};

struct LineOfSightMeasurement {
  Eigen::Vector3d los = Eigen::Vector3d::UnitZ();  // unit, camera -> body centre
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero();     // rank 2, rad^2, tangent plane
};

enum class CrSolver {
  kLeastSquares,       // H n = 1 by QR (Christian 2021)
  kTotalLeastSquares,  // [H 1] [n; -1] = 0 by SVD
  // Least squares with the second-order noise terms removed from the normal equations:
  // sum w (h h^T - sigma^2 J J^T) n = sum w h (1 - sigma^2 |J|_F^2 / 2), J = ds'/d(u, v). The
  // plain LS and TLS solutions are biased at O(sigma^2) (errors in the variables, and the
  // normalisation of noisy rays); on a 90 px body with 0.5 px noise the bias is ~0.16 sigma along
  // the line of sight, which 1000-draw Monte Carlo resolves. This one is consistent.
  kBiasCorrected,
};

struct ChristianRobinsonOptions {
  double pixel_sigma_px = 0.0;  // isotropic limb-point noise; <= 0: estimated from residuals
  CrSolver solver = CrSolver::kBiasCorrected;
  bool weighted = true;  // per-point weights from the propagated pixel noise
  void validate() const;
};

// limb_px: limb points in measured (distorted) pixels; the camera model inverts the distortion
// and its Jacobian carries the pixel noise into the rays. R_cam_body maps the body's principal-axis
// frame to the camera frame (from the attitude estimate and the body's rotation model). Needs >= 3
// points.
PositionMeasurement christianRobinson(const Camera& cam, std::span<const Eigen::Vector2d> limb_px,
                                      const Eigen::Matrix3d& R_cam_body, const TriaxialBody& body,
                                      const ChristianRobinsonOptions& options = {});

struct EllipseOpnavOptions {
  int max_iterations = 20;           // Christian: converges in 3-4
  double tolerance_px = 1e-9;        // on the centre shift
  int limb_samples = 36;             // ellipse points used in Eq 4.85
  double derivative_step_px = 1e-3;  // for the covariance propagation
  // runNavigation rejects a free-ellipse fit whose shape_chi2 exceeds this chi^2 quantile
  // (Christian §4.7.2: the spread of Eq 4.85 flags the partial-limb failure of Fig 4.24);
  // >= 1 disables the test.
  double shape_gate_probability = 0.999;
  // Compute shape_chi2 (given a covariance): 11 Eq 4.85 solves and a limb_samples² eigen-
  // decomposition, so callers that do not gate on it switch it off.
  bool shape_test = true;
  void validate() const;
};

// ellipse: the fitted limb in pinhole pixels (limb points undistorted before the fit, camera.hpp).
// ellipse_cov: covariance of (u0, v0, a, b, theta) in px^2 and rad^2 (use circleParameterCovariance
// for a circle fit); if absent, P_cam is zero.
PositionMeasurement horizonFromEllipse(
    const Camera& cam, const Ellipse& ellipse, const Eigen::Matrix3d& R_cam_body,
    const TriaxialBody& body, const std::optional<Eigen::Matrix<double, 5, 5>>& ellipse_cov,
    const EllipseOpnavOptions& options = {});

// (u0, v0, r) covariance of a circle fit as a covariance of (u0, v0, a, b, theta) with a = b = r.
Eigen::Matrix<double, 5, 5> circleParameterCovariance(const Eigen::Matrix3d& cov_u0_v0_r);

// R_icrf_cam maps camera to ICRF; P_theta (optional) is the attitude error covariance (rad^2,
// small rotation of the camera frame), added as rho^2 [r x] P_theta [r x]^T.
InertialPosition toIcrf(const PositionMeasurement& m, const Eigen::Matrix3d& R_icrf_cam,
                        const std::optional<Eigen::Matrix3d>& P_theta = std::nullopt);
RangeMeasurement rangeOnly(const PositionMeasurement& m);
LineOfSightMeasurement lineOfSightOnly(const PositionMeasurement& m);

// Predicted limb conic (pinhole pixels) of the body at r_cam (Christian Eqs 4.88-4.93 with K).
Eigen::Matrix3d predictedLimbConic(const Camera& cam, const Eigen::Vector3d& r_cam,
                                   const Eigen::Matrix3d& A_cam);

}  // namespace opnavsim::nav
