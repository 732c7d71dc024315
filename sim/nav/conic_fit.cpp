#include "sim/nav/conic_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "opnavsim/error.hpp"

namespace opnavsim::nav {
namespace {

Eigen::Matrix2d rotation(double theta) {
  Eigen::Matrix2d r;
  r << std::cos(theta), -std::sin(theta), std::sin(theta), std::cos(theta);
  return r;
}

double wrapPi(double theta) {
  double t = std::fmod(theta, std::numbers::pi);
  if (t < 0.0) t += std::numbers::pi;
  return t;
}

// Closest point on the axis-aligned ellipse (x/e0)^2 + (y/e1)^2 = 1, e0 >= e1 > 0, to (y0, y1) in
// the first quadrant (y0, y1 >= 0). Lagrange condition x_i = e_i^2 y_i / (t + e_i^2), with t the
// root of sum (e_i y_i / (t + e_i^2))^2 = 1, bracketed and found by bisection.
Eigen::Vector2d closestFirstQuadrant(double e0, double e1, double y0, double y1) {
  if (y1 > 0.0) {
    if (y0 > 0.0) {
      const double z0 = e0 * y0;
      const double z1 = e1 * y1;
      const double e0s = e0 * e0;
      const double e1s = e1 * e1;
      double lo = -e1s + z1;
      double hi = -e1s + std::hypot(z0, z1);
      for (int it = 0; it < 200; ++it) {
        const double t = 0.5 * (lo + hi);
        if (t == lo || t == hi) break;
        const double f0 = z0 / (t + e0s);
        const double f1 = z1 / (t + e1s);
        const double g = f0 * f0 + f1 * f1 - 1.0;
        if (g > 0.0) {
          lo = t;
        } else if (g < 0.0) {
          hi = t;
        } else {
          lo = hi = t;
          break;
        }
      }
      const double t = 0.5 * (lo + hi);
      return {e0s * y0 / (t + e0s), e1s * y1 / (t + e1s)};
    }
    return {0.0, e1};
  }
  const double numer = e0 * y0;
  const double denom = e0 * e0 - e1 * e1;
  if (numer < denom) {
    const double x0 = e0 * numer / denom;
    const double r = x0 / e0;
    return {x0, e1 * std::sqrt(std::max(0.0, 1.0 - r * r))};
  }
  return {e0, 0.0};
}

}  // namespace

Eigen::Matrix3d ellipseToConic(const Ellipse& e) {
  const Eigen::Matrix2d r = rotation(e.theta);
  const Eigen::Matrix2d q =
      r * Eigen::Vector2d(1.0 / (e.a * e.a), 1.0 / (e.b * e.b)).asDiagonal() * r.transpose();
  Eigen::Matrix3d c;
  c.topLeftCorner<2, 2>() = q;
  const Eigen::Vector2d qc = q * e.center;
  c.topRightCorner<2, 1>() = -qc;
  c.bottomLeftCorner<1, 2>() = -qc.transpose();
  c(2, 2) = e.center.dot(qc) - 1.0;
  return c;
}

Eigen::Matrix3d circleToConic(const Circle& c) {
  return ellipseToConic(Ellipse{c.center, c.radius, c.radius, 0.0});
}

std::optional<Ellipse> conicToEllipse(const Eigen::Matrix3d& conic_in) {
  const Eigen::Matrix3d conic = 0.5 * (conic_in + conic_in.transpose());
  const Eigen::Matrix2d q = conic.topLeftCorner<2, 2>();
  const Eigen::Vector2d l = conic.topRightCorner<2, 1>();
  const double det = q.determinant();
  const double scale = q.norm();
  if (!(scale > 0.0) || !(det > 1e-14 * scale * scale)) return std::nullopt;
  const Eigen::Vector2d center = -q.ldlt().solve(l);
  const double f0 = conic(2, 2) + l.dot(center);
  if (f0 == 0.0) return std::nullopt;
  const Eigen::Matrix2d m = q / (-f0);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(m);
  const Eigen::Vector2d lam = es.eigenvalues();
  if (!(lam(0) > 0.0) || !(lam(1) > 0.0)) return std::nullopt;
  Ellipse e;
  e.center = center;
  e.a = 1.0 / std::sqrt(lam(0));
  e.b = 1.0 / std::sqrt(lam(1));
  const Eigen::Vector2d major = es.eigenvectors().col(0);
  e.theta = wrapPi(std::atan2(major.y(), major.x()));
  return e;
}

Eigen::Vector2d ellipsePoint(const Ellipse& e, double phi) {
  return e.center + rotation(e.theta) * Eigen::Vector2d(e.a * std::cos(phi), e.b * std::sin(phi));
}

Eigen::Matrix<double, 5, 1> regularEllipseParameters(const Ellipse& e) {
  const double m = 0.5 * (e.a - e.b);
  Eigen::Matrix<double, 5, 1> q;
  q << e.center.x(), e.center.y(), 0.5 * (e.a + e.b), m * std::cos(2.0 * e.theta),
      m * std::sin(2.0 * e.theta);
  return q;
}

Ellipse ellipseFromRegularParameters(const Eigen::Matrix<double, 5, 1>& q) {
  const double m = std::hypot(q(3), q(4));
  double theta = 0.5 * std::atan2(q(4), q(3));
  if (theta < 0.0) theta += std::numbers::pi;
  return Ellipse{{q(0), q(1)}, q(2) + m, q(2) - m, theta};
}

Eigen::MatrixXd orthogonalDistanceJacobian(
    const std::function<Ellipse(const Eigen::VectorXd&)>& ellipse_of, const Eigen::VectorXd& q,
    const Eigen::VectorXd& steps, std::span<const Eigen::Vector2d> pts) {
  const auto n = static_cast<Eigen::Index>(pts.size());
  Eigen::MatrixXd j(n, q.size());
  for (Eigen::Index k = 0; k < q.size(); ++k) {
    const double h = steps(k);
    Eigen::VectorXd qp = q, qm = q;
    qp(k) += h;
    qm(k) -= h;
    const Ellipse ep = ellipse_of(qp), em = ellipse_of(qm);
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto& x = pts[static_cast<std::size_t>(i)];
      j(i, k) = (ellipseSignedDistance(ep, x) - ellipseSignedDistance(em, x)) / (2.0 * h);
    }
  }
  return j;
}

Ellipse refineEllipseGeometric(const Ellipse& initial, std::span<const Eigen::Vector2d> pts,
                               int max_iterations, double tolerance_px) {
  const auto n = static_cast<Eigen::Index>(pts.size());
  if (n < 6) return initial;
  Eigen::Matrix<double, 5, 1> q = regularEllipseParameters(initial);
  const auto ellipse_of = [](const Eigen::VectorXd& x) {
    return ellipseFromRegularParameters(Eigen::Matrix<double, 5, 1>(x));
  };
  const auto distances = [&](const Ellipse& e) {
    Eigen::VectorXd out(n);
    for (Eigen::Index i = 0; i < n; ++i)
      out(i) = ellipseSignedDistance(e, pts[static_cast<std::size_t>(i)]);
    return out;
  };
  Eigen::VectorXd d = distances(ellipseFromRegularParameters(q));
  for (int it = 0; it < max_iterations; ++it) {
    const double a = ellipseFromRegularParameters(q).a;
    const Eigen::MatrixXd j = orthogonalDistanceJacobian(
        ellipse_of, q, Eigen::VectorXd::Constant(5, 1e-5 * std::max(1.0, a)), pts);
    Eigen::Matrix<double, 5, 1> step = j.colPivHouseholderQr().solve(-d);
    if (!step.allFinite()) break;
    // Backtracking: a Gauss-Newton step on a short arc can overshoot. The accepted step's
    // distances are the next iteration's residuals.
    bool better = false;
    for (int halving = 0; halving < 8; ++halving) {
      const Eigen::Matrix<double, 5, 1> next = q + step;
      if (next(2) - std::hypot(next(3), next(4)) > 0.0) {
        Eigen::VectorXd dn = distances(ellipseFromRegularParameters(next));
        if (dn.squaredNorm() <= d.squaredNorm()) {
          q = next;
          d = std::move(dn);
          better = true;
          break;
        }
      }
      step *= 0.5;
    }
    if (!better || step.norm() < tolerance_px) break;
  }
  return ellipseFromRegularParameters(q);
}

double ellipseArcFraction(const Ellipse& e, std::span<const Eigen::Vector2d> pts) {
  if (pts.size() < 2) return 0.0;
  const Eigen::Matrix2d r = rotation(e.theta);
  std::vector<double> phi;
  phi.reserve(pts.size());
  for (const auto& p : pts) {
    const Eigen::Vector2d local = r.transpose() * (p - e.center);
    phi.push_back(std::atan2(local.y() / e.b, local.x() / e.a));
  }
  std::sort(phi.begin(), phi.end());
  double widest = 2.0 * std::numbers::pi - (phi.back() - phi.front());  // the gap across ±pi
  for (std::size_t i = 1; i < phi.size(); ++i)
    widest = std::max(widest, phi[i] - phi[i - 1]);
  return 1.0 - widest / (2.0 * std::numbers::pi);
}

double ellipseSignedDistance(const Ellipse& e, const Eigen::Vector2d& p, Eigen::Vector2d* foot) {
  const Eigen::Matrix2d r = rotation(e.theta);
  const Eigen::Vector2d local = r.transpose() * (p - e.center);
  const double e0 = std::max(e.a, e.b);
  const double e1 = std::min(e.a, e.b);
  // Work in the frame whose x axis is the longer axis.
  const bool swapped = e.b > e.a;
  const double lx = swapped ? local.y() : local.x();
  const double ly = swapped ? local.x() : local.y();
  Eigen::Vector2d q;
  if (e0 == e1) {
    const double n = std::hypot(lx, ly);
    q = n > 0.0 ? Eigen::Vector2d(e0 * std::abs(lx) / n, e0 * std::abs(ly) / n)
                : Eigen::Vector2d(e0, 0.0);
  } else {
    q = closestFirstQuadrant(e0, e1, std::abs(lx), std::abs(ly));
  }
  const Eigen::Vector2d qs(std::copysign(q.x(), lx), std::copysign(q.y(), ly));
  const double d = std::hypot(qs.x() - lx, qs.y() - ly);
  const double level = (lx / e0) * (lx / e0) + (ly / e1) * (ly / e1);
  if (foot != nullptr) {
    const Eigen::Vector2d ql = swapped ? Eigen::Vector2d(qs.y(), qs.x()) : qs;
    *foot = e.center + r * ql;
  }
  return level < 1.0 ? -d : d;
}

std::optional<Circle> fitCircleTaubin(std::span<const Eigen::Vector2d> pts) {
  const auto n = static_cast<Eigen::Index>(pts.size());
  if (n < 3) return std::nullopt;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : pts)
    mean += p;
  mean /= static_cast<double>(n);
  Eigen::VectorXd z(n);
  Eigen::MatrixXd xy(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    xy.row(i) = (pts[static_cast<std::size_t>(i)] - mean).transpose();
    z(i) = xy.row(i).squaredNorm();
  }
  const double zbar = z.mean();
  if (!(zbar > 0.0)) return std::nullopt;
  const double s = 2.0 * std::sqrt(zbar);
  Eigen::MatrixXd z0(n, 3);
  z0.col(0) = (z.array() - zbar) / s;
  z0.rightCols<2>() = xy;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(z0, Eigen::ComputeThinV);
  const Eigen::Vector3d a0 = svd.matrixV().col(2);
  const double a = a0(0) / s;
  const double b = a0(1);
  const double c = a0(2);
  if (!(std::abs(a) > 1e-12 * std::hypot(b, c) / std::sqrt(zbar))) return std::nullopt;
  const double d = -a * zbar;
  Circle out;
  out.center = mean + Eigen::Vector2d(-b / (2.0 * a), -c / (2.0 * a));
  const double disc = b * b + c * c - 4.0 * a * d;
  if (!(disc > 0.0)) return std::nullopt;
  out.radius = std::sqrt(disc) / (2.0 * std::abs(a));
  return out;
}

std::optional<Eigen::Matrix3d> fitConicHalirFlusser(std::span<const Eigen::Vector2d> pts) {
  const auto n = static_cast<Eigen::Index>(pts.size());
  if (n < 5) return std::nullopt;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Vector2d lo = pts[0], hi = pts[0];
  for (const auto& p : pts) {
    mean += p;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  mean /= static_cast<double>(n);
  const double s = 0.5 * (hi - lo).maxCoeff();
  if (!(s > 0.0)) return std::nullopt;
  Eigen::MatrixXd d1(n, 3), d2(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector2d p = (pts[static_cast<std::size_t>(i)] - mean) / s;
    d1.row(i) << p.x() * p.x(), p.x() * p.y(), p.y() * p.y();
    d2.row(i) << p.x(), p.y(), 1.0;
  }
  const Eigen::Matrix3d s1 = d1.transpose() * d1;
  const Eigen::Matrix3d s2 = d1.transpose() * d2;
  const Eigen::Matrix3d s3 = d2.transpose() * d2;
  Eigen::FullPivLU<Eigen::Matrix3d> lu(s3);
  if (!lu.isInvertible()) return std::nullopt;
  const Eigen::Matrix3d t = -lu.solve(s2.transpose());
  const Eigen::Matrix3d m = s1 + s2 * t;
  Eigen::Matrix3d mc;  // C1^{-1} M with C1 = [[0,0,2],[0,-1,0],[2,0,0]]
  mc.row(0) = 0.5 * m.row(2);
  mc.row(1) = -m.row(1);
  mc.row(2) = 0.5 * m.row(0);
  Eigen::EigenSolver<Eigen::Matrix3d> es(mc);
  int best = -1;
  double best_lambda = std::numeric_limits<double>::infinity();
  Eigen::Vector3d a1 = Eigen::Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3cd vc = es.eigenvectors().col(k);
    if (vc.imag().norm() > 1e-9 * vc.norm()) continue;
    const Eigen::Vector3d v = vc.real();
    const double cond = 4.0 * v(0) * v(2) - v(1) * v(1);
    if (cond <= 0.0) continue;
    const double lambda = std::abs(es.eigenvalues()(k).real());
    if (lambda < best_lambda) {
      best_lambda = lambda;
      best = k;
      a1 = v;
    }
  }
  if (best < 0) return std::nullopt;
  const Eigen::Vector3d a2 = t * a1;
  Eigen::Matrix3d cn;
  cn << a1(0), 0.5 * a1(1), 0.5 * a2(0), 0.5 * a1(1), a1(2), 0.5 * a2(1), 0.5 * a2(0), 0.5 * a2(1),
      a2(2);
  Eigen::Matrix3d h;  // normalised = H * pixel
  h << 1.0 / s, 0.0, -mean.x() / s, 0.0, 1.0 / s, -mean.y() / s, 0.0, 0.0, 1.0;
  Eigen::Matrix3d c = h.transpose() * cn * h;
  c /= c.norm();
  return c;
}

std::optional<Ellipse> fitEllipseHalirFlusser(std::span<const Eigen::Vector2d> pts) {
  const auto c = fitConicHalirFlusser(pts);
  if (!c) return std::nullopt;
  return conicToEllipse(*c);
}

FixedRatioEllipseFit fitEllipseFixedRatio(std::span<const Eigen::Vector2d> pts, double rho,
                                          const Ellipse& initial,
                                          const FixedRatioEllipseFitOptions& options) {
  if (!(rho > 0.0 && rho <= 1.0)) throw InputError("fitEllipseFixedRatio: rho must be in (0, 1]");
  if (pts.size() < 4) throw InputError("fitEllipseFixedRatio: needs at least 4 points");
  const auto n = static_cast<Eigen::Index>(pts.size());
  Eigen::Vector4d beta(initial.center.x(), initial.center.y(), initial.a, initial.theta);

  auto evaluate = [&](const Eigen::Vector4d& bt, Eigen::VectorXd& res, Eigen::MatrixXd* jac) {
    const Ellipse e{{bt(0), bt(1)}, std::abs(bt(2)), std::abs(bt(2)) * rho, bt(3)};
    const Eigen::Matrix2d r = rotation(e.theta);
    Eigen::Matrix2d dr;
    dr << -std::sin(e.theta), -std::cos(e.theta), std::cos(e.theta), -std::sin(e.theta);
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::Vector2d foot;
      res(i) = ellipseSignedDistance(e, pts[static_cast<std::size_t>(i)], &foot);
      if (jac == nullptr) continue;
      const Eigen::Vector2d ql = r.transpose() * (foot - e.center);
      const double phi = std::atan2(ql.y() / e.b, ql.x() / e.a);
      Eigen::Vector2d nrm = r * Eigen::Vector2d(ql.x() / (e.a * e.a), ql.y() / (e.b * e.b));
      nrm.normalize();
      const Eigen::Vector2d unit(std::cos(phi), rho * std::sin(phi));
      jac->row(i) << -nrm.x(), -nrm.y(), -nrm.dot(r * unit), -nrm.dot(dr * (e.a * unit));
    }
  };

  Eigen::VectorXd res(n), res_try(n);
  Eigen::MatrixXd jac(n, 4);
  evaluate(beta, res, &jac);
  double cost = res.squaredNorm();
  double lambda = 1e-3;
  FixedRatioEllipseFit out;
  for (int it = 0; it < options.max_iterations; ++it) {
    out.iterations = it + 1;
    const Eigen::Matrix4d jtj = jac.transpose() * jac;
    const Eigen::Vector4d g = jac.transpose() * res;
    bool improved = false;
    Eigen::Vector4d step = Eigen::Vector4d::Zero();
    for (int tries = 0; tries < 20; ++tries) {
      Eigen::Matrix4d a = jtj;
      for (int k = 0; k < 4; ++k)
        a(k, k) += lambda * std::max(jtj(k, k), 1e-12);
      step = -a.ldlt().solve(g);
      const Eigen::Vector4d trial = beta + step;
      evaluate(trial, res_try, nullptr);
      const double c_try = res_try.squaredNorm();
      if (c_try <= cost) {
        beta = trial;
        cost = c_try;
        lambda = std::max(lambda * 0.3, 1e-12);
        improved = true;
        break;
      }
      lambda *= 10.0;
    }
    if (!improved) {
      out.converged = true;  // no descent possible: at a minimum to machine precision
      break;
    }
    evaluate(beta, res, &jac);
    if (step.norm() < options.step_tolerance) {
      out.converged = true;
      break;
    }
  }
  out.ellipse =
      Ellipse{{beta(0), beta(1)}, std::abs(beta(2)), std::abs(beta(2)) * rho, wrapPi(beta(3))};
  out.rms_residual = std::sqrt(cost / static_cast<double>(n));
  return out;
}

}  // namespace opnavsim::nav
