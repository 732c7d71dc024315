#include "sim/nav/horizon_opnav.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "opnavsim/error.hpp"

namespace opnavsim::nav {

void TriaxialBody::validate() const {
  if (!(a > 0.0 && b > 0.0 && c > 0.0)) throw InputError("TriaxialBody: semi-axes must be > 0");
}

Eigen::Matrix3d TriaxialBody::shapeMatrix() const {
  return Eigen::Vector3d(1.0 / (a * a), 1.0 / (b * b), 1.0 / (c * c)).asDiagonal();
}

void ChristianRobinsonOptions::validate() const {
  if (!std::isfinite(pixel_sigma_px))
    throw InputError("ChristianRobinsonOptions: pixel_sigma_px must be finite");
}

void EllipseOpnavOptions::validate() const {
  if (max_iterations < 1 || limb_samples < 3 || !(tolerance_px > 0.0) ||
      !(derivative_step_px > 0.0) || !(shape_gate_probability > 0.0))
    throw InputError("EllipseOpnavOptions: values out of range");
}

Eigen::Matrix3d predictedLimbConic(const Camera& cam, const Eigen::Vector3d& r,
                                   const Eigen::Matrix3d& A) {
  const Eigen::Matrix3d m = A * r * r.transpose() * A - (r.dot(A * r) - 1.0) * A;
  const Eigen::Matrix3d ki = inverseK(cam);
  return ki.transpose() * m * ki;
}

PositionMeasurement christianRobinson(const Camera& cam, std::span<const Eigen::Vector2d> limb_px,
                                      const Eigen::Matrix3d& R_cam_body, const TriaxialBody& body,
                                      const ChristianRobinsonOptions& o) {
  body.validate();
  o.validate();
  const auto m = static_cast<Eigen::Index>(limb_px.size());
  if (m < 3) throw InputError("christianRobinson: needs at least 3 limb points");
  const Eigen::Matrix3d q = Eigen::Vector3d(1.0 / body.a, 1.0 / body.b, 1.0 / body.c).asDiagonal();
  const Eigen::Matrix3d bmat = q * R_cam_body.transpose();  // A_cam = B^T B
  Eigen::MatrixXd h(m, 3);
  std::vector<Eigen::Matrix<double, 3, 2>> jac(static_cast<std::size_t>(m));
  for (Eigen::Index i = 0; i < m; ++i) {
    const Eigen::Vector2d& p = limb_px[static_cast<std::size_t>(i)];
    // Measured pixel -> unit line of sight, distortion inverted; ds/d(u, v) from the model.
    Camera::Jacobian32 ds_duv;
    Eigen::Vector3d s;
    try {
      s = cam.ray(p, &ds_duv);
    } catch (const std::domain_error& e) {
      throw InputError(std::string("christianRobinson: limb point beyond the distortion fold: ") +
                       e.what());
    }
    const Eigen::Vector3d bs = bmat * s;
    const double nb = bs.norm();
    const Eigen::Vector3d sp = bs / nb;
    h.row(i) = sp.transpose();
    // d s'/d(u, v) = (I - s' s'^T) / |B s| * B * ds/d(u, v)
    jac[static_cast<std::size_t>(i)] =
        (Eigen::Matrix3d::Identity() - sp * sp.transpose()) / nb * bmat * ds_duv;
  }
  // Per-point residual variance for unit pixel sigma: n^T J J^T n.
  auto unitVariances = [&](const Eigen::Vector3d& nv) {
    Eigen::VectorXd var(m);
    for (Eigen::Index i = 0; i < m; ++i)
      var(i) = (jac[static_cast<std::size_t>(i)].transpose() * nv).squaredNorm();
    return var;
  };
  auto solve = [&](const Eigen::VectorXd& w, CrSolver solver, double sigma2) -> Eigen::Vector3d {
    if (solver == CrSolver::kLeastSquares) {
      const Eigen::MatrixXd hw = w.cwiseSqrt().asDiagonal() * h;
      return hw.colPivHouseholderQr().solve(w.cwiseSqrt());
    }
    if (solver == CrSolver::kTotalLeastSquares) {
      Eigen::MatrixXd z(m, 4);
      z.leftCols<3>() = w.cwiseSqrt().asDiagonal() * h;
      z.col(3) = w.cwiseSqrt();
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(z, Eigen::ComputeThinV);
      const Eigen::Vector4d v = svd.matrixV().col(3);
      if (std::abs(v(3)) < 1e-300) throw InputError("christianRobinson: degenerate limb geometry");
      return -v.head<3>() / v(3);  // [H 1] [n; -1] = 0: v is proportional to [n; -1]
    }
    Eigen::Matrix3d mm = Eigen::Matrix3d::Zero();
    Eigen::Vector3d bb = Eigen::Vector3d::Zero();
    for (Eigen::Index i = 0; i < m; ++i) {
      const auto& ji = jac[static_cast<std::size_t>(i)];
      const Eigen::Vector3d hi = h.row(i).transpose();
      mm += w(i) * (hi * hi.transpose() - sigma2 * ji * ji.transpose());
      bb += w(i) * hi * (1.0 - 0.5 * sigma2 * ji.squaredNorm());
    }
    return mm.ldlt().solve(bb);
  };
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(m);
  // First pass: unweighted LS, which also estimates sigma if it is not given.
  Eigen::Vector3d n = solve(ones, CrSolver::kLeastSquares, 0.0);
  Eigen::VectorXd var = unitVariances(n);
  double sigma2 = o.pixel_sigma_px * o.pixel_sigma_px;
  if (!(o.pixel_sigma_px > 0.0)) {
    double chi2 = 0.0;
    for (Eigen::Index i = 0; i < m; ++i) {
      const double r = h.row(i).dot(n) - 1.0;
      chi2 += r * r / var(i);
    }
    sigma2 = chi2 / static_cast<double>(std::max<Eigen::Index>(m - 3, 1));
  }
  const Eigen::VectorXd w = o.weighted ? Eigen::VectorXd(var.cwiseInverse()) : ones;
  n = solve(w, o.solver, sigma2);
  var = unitVariances(n);
  Eigen::Matrix3d info = Eigen::Matrix3d::Zero();
  for (Eigen::Index i = 0; i < m; ++i)
    info += h.row(i).transpose() * h.row(i) / var(i);
  const double nn = n.squaredNorm();
  if (!(nn > 1.0)) throw InputError("christianRobinson: solution inside the body (n^T n <= 1)");
  const Eigen::Matrix3d pn = sigma2 * info.inverse();
  const double k = std::sqrt(nn - 1.0);
  const Eigen::Matrix3d back = R_cam_body * q.inverse();
  PositionMeasurement out;
  out.r_cam = back * n / k;
  const Eigen::Matrix3d dr_dn =
      back * (Eigen::Matrix3d::Identity() / k - n * n.transpose() / (k * k * k));
  out.P_cam = dr_dn * pn * dr_dn.transpose();
  out.points_used = static_cast<int>(m);
  return out;
}

namespace {

struct EllipseSolve {
  Eigen::Vector3d r;
  int iterations;
  double spread;
  Eigen::VectorXd deviation;  // rho_i - mean(rho) per limb sample (Eq 4.85), m; NaN if invalid
};

// image_frame_samples: the limb samples at parameter angles counted from +u instead of from the
// major axis, so that they do not turn with theta (which is arbitrary on a near-circle).
EllipseSolve solveEllipse(const Camera& cam, const Ellipse& e, const Eigen::Matrix3d& A,
                          const EllipseOpnavOptions& o, bool image_frame_samples = false) {
  std::vector<Eigen::Vector3d> limb;
  for (int k = 0; k < o.limb_samples; ++k) {
    const double phi = 2.0 * std::numbers::pi * k / o.limb_samples;
    limb.push_back(pinholeRay(cam, ellipsePoint(e, image_frame_samples ? phi - e.theta : phi)));
  }
  Eigen::Vector2d guess = e.center;
  EllipseSolve s{Eigen::Vector3d::Zero(), 0, 0.0, Eigen::VectorXd(o.limb_samples)};
  for (int it = 0; it < o.max_iterations; ++it) {
    s.iterations = it + 1;
    const Eigen::Vector3d ec = pinholeRay(cam, guess);
    double sum = 0.0, sum2 = 0.0;
    int cnt = 0;
    for (int k = 0; k < o.limb_samples; ++k) {
      const Eigen::Vector3d& ei = limb[static_cast<std::size_t>(k)];
      const double a_ci = ec.dot(A * ei);
      const double q = ec.dot(A * ec) - a_ci * a_ci / ei.dot(A * ei);  // Eq 4.85
      s.deviation(k) = std::numeric_limits<double>::quiet_NaN();
      if (!(q > 0.0)) continue;
      const double rho = 1.0 / std::sqrt(q);
      s.deviation(k) = rho;
      sum += rho;
      sum2 += rho * rho;
      ++cnt;
    }
    if (cnt == 0) throw InputError("horizonFromEllipse: no valid limb direction (Eq 4.85)");
    const double rho = sum / cnt;
    s.spread = std::sqrt(std::max(0.0, sum2 / cnt - rho * rho));
    s.deviation.array() -= rho;
    s.r = rho * ec;
    const auto pred = conicToEllipse(predictedLimbConic(cam, s.r, A));
    if (!pred) throw InputError("horizonFromEllipse: predicted limb is not an ellipse");
    const Eigen::Vector2d shift = e.center - pred->center;
    guess += shift;
    if (shift.norm() < o.tolerance_px) break;
  }
  s.r = s.r.norm() * pinholeRay(cam, guess);
  return s;
}

using Vector5d = Eigen::Matrix<double, 5, 1>;
using Matrix5d = Eigen::Matrix<double, 5, 5>;

// d(u0, v0, s, e1, e2) / d(u0, v0, a, b, theta).
Matrix5d regularParameterJacobian(const Ellipse& e) {
  const double m = 0.5 * (e.a - e.b), c = std::cos(2.0 * e.theta), s = std::sin(2.0 * e.theta);
  Matrix5d t = Matrix5d::Zero();
  t(0, 0) = t(1, 1) = 1.0;
  t(2, 2) = t(2, 3) = 0.5;
  t(3, 2) = 0.5 * c, t(3, 3) = -0.5 * c, t(3, 4) = -2.0 * m * s;
  t(4, 2) = 0.5 * s, t(4, 3) = -0.5 * s, t(4, 4) = 2.0 * m * c;
  return t;
}

struct ShapeTest {
  double chi2 = 0.0;
  int dof = 0;
};

// Christian §4.7.2: the spread of the Eq 4.85 ranges over the limb is a fit-validity test. Here
// the deviations d_i = rho_i - mean(rho) are linearised in the ellipse parameters (d = 0 on the
// three-parameter family of ellipses that are images of the body) and weighed by their
// covariance from the ellipse's: chi^2 = d^T C_d^+ d over the non-null eigen-directions of C_d.
ShapeTest shapeConsistency(const Camera& cam, const Ellipse& e, const Eigen::Matrix3d& A,
                           const EllipseOpnavOptions& o, const Matrix5d& ellipse_cov) {
  const Eigen::VectorXd deviation = solveEllipse(cam, e, A, o, true).deviation;
  if (!deviation.allFinite()) return {};
  const Matrix5d t = regularParameterJacobian(e);
  const Matrix5d pq = t * ellipse_cov * t.transpose();
  const Vector5d q0 = regularEllipseParameters(e);
  const double h = o.derivative_step_px;
  Eigen::MatrixXd jd(deviation.size(), 5);
  for (int k = 0; k < 5; ++k) {
    Vector5d qp = q0, qm = q0;
    qp(k) += h;
    qm(k) -= h;
    const Eigen::VectorXd dp =
        solveEllipse(cam, ellipseFromRegularParameters(qp), A, o, true).deviation;
    const Eigen::VectorXd dm =
        solveEllipse(cam, ellipseFromRegularParameters(qm), A, o, true).deviation;
    if (!dp.allFinite() || !dm.allFinite()) return {};
    jd.col(k) = (dp - dm) / (2.0 * h);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(jd * pq * jd.transpose());
  const double top = es.eigenvalues().maxCoeff();
  ShapeTest out;
  if (!(top > 0.0)) return out;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
    const double lambda = es.eigenvalues()(i);
    if (!(lambda > 1e-6 * top)) continue;  // null directions (finite-difference noise)
    const double z = es.eigenvectors().col(i).dot(deviation);
    out.chi2 += z * z / lambda;
    ++out.dof;
  }
  return out;
}

}  // namespace

PositionMeasurement horizonFromEllipse(const Camera& cam, const Ellipse& ellipse,
                                       const Eigen::Matrix3d& R_cam_body, const TriaxialBody& body,
                                       const std::optional<Eigen::Matrix<double, 5, 5>>& cov,
                                       const EllipseOpnavOptions& o) {
  body.validate();
  o.validate();
  const Eigen::Matrix3d A = R_cam_body * body.shapeMatrix() * R_cam_body.transpose();
  const EllipseSolve s = solveEllipse(cam, ellipse, A, o);
  PositionMeasurement out;
  out.r_cam = s.r;
  out.iterations = s.iterations;
  out.range_spread_m = s.spread;
  out.points_used = o.limb_samples;
  if (cov) {
    Eigen::Matrix<double, 3, 5> j;
    const double h = o.derivative_step_px;
    for (int k = 0; k < 5; ++k) {
      Ellipse ep = ellipse, em = ellipse;
      const double step = k == 4 ? h / std::max(ellipse.a, 1.0) : h;  // theta in rad
      auto bump = [&](Ellipse& e, double d) {
        switch (k) {
          case 0:
            e.center.x() += d;
            break;
          case 1:
            e.center.y() += d;
            break;
          case 2:
            e.a += d;
            break;
          case 3:
            e.b += d;
            break;
          default:
            e.theta += d;
            break;
        }
      };
      bump(ep, step);
      bump(em, -step);
      j.col(k) = (solveEllipse(cam, ep, A, o).r - solveEllipse(cam, em, A, o).r) / (2.0 * step);
    }
    out.P_cam = j * (*cov) * j.transpose();
    if (o.shape_test) {
      const ShapeTest shape = shapeConsistency(cam, ellipse, A, o, *cov);
      out.shape_chi2 = shape.chi2;
      out.shape_dof = shape.dof;
    }
  }
  return out;
}

Eigen::Matrix<double, 5, 5> circleParameterCovariance(const Eigen::Matrix3d& c3) {
  Eigen::Matrix<double, 5, 3> t = Eigen::Matrix<double, 5, 3>::Zero();
  t(0, 0) = 1.0;
  t(1, 1) = 1.0;
  t(2, 2) = 1.0;
  t(3, 2) = 1.0;
  return t * c3 * t.transpose();
}

InertialPosition toIcrf(const PositionMeasurement& m, const Eigen::Matrix3d& R_icrf_cam,
                        const std::optional<Eigen::Matrix3d>& P_theta) {
  InertialPosition out;
  out.r_icrf = R_icrf_cam * m.r_cam;
  Eigen::Matrix3d p = m.P_cam;
  if (P_theta) {
    // Camera-frame attitude error dtheta moves the apparent vector by -dtheta x r = [r x] dtheta.
    Eigen::Matrix3d rx;
    rx << 0, -m.r_cam.z(), m.r_cam.y(), m.r_cam.z(), 0, -m.r_cam.x(), -m.r_cam.y(), m.r_cam.x(), 0;
    p += rx * (*P_theta) * rx.transpose();
  }
  out.P_icrf = R_icrf_cam * p * R_icrf_cam.transpose();
  return out;
}

RangeMeasurement rangeOnly(const PositionMeasurement& m) {
  const double rho = m.r_cam.norm();
  const Eigen::Vector3d u = m.r_cam / rho;
  return {rho, std::sqrt(std::max(0.0, u.dot(m.P_cam * u)))};
}

LineOfSightMeasurement lineOfSightOnly(const PositionMeasurement& m) {
  const double rho = m.r_cam.norm();
  LineOfSightMeasurement l;
  l.los = m.r_cam / rho;
  const Eigen::Matrix3d proj = (Eigen::Matrix3d::Identity() - l.los * l.los.transpose()) / rho;
  l.P = proj * m.P_cam * proj.transpose();
  return l;
}

}  // namespace opnavsim::nav
