#include "scanmend/fill/rim_implicit.h"

#include <cmath>

#include <Eigen/Dense>

namespace scanmend {

RimImplicit::RimImplicit(std::span<const Vec3f> points, std::span<const Vec3f> normals,
                         float offset, const Vec3f& center, float scale, double smoothing)
    : center_(center.cast<double>()), scale_(scale > 0 ? scale : 1) {
  const std::size_t n = points.size();
  if (n < 4 || normals.size() != n || !(offset > 0)) return;
  const double eps = offset / scale_;
  std::vector<Eigen::Vector3d> c;
  std::vector<double> value;
  c.reserve(3 * n);
  value.reserve(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p = (points[i].cast<double>() - center_) / scale_;
    const Eigen::Vector3d m = normals[i].cast<double>().normalized();
    for (const double sign : {0.0, 1.0, -1.0}) {
      c.push_back(p + sign * eps * m);
      value.push_back(sign * eps);
    }
  }
  // [K P; Pᵀ 0] [w; a] = [f; 0] with K_ij = |c_i − c_j|³, the triharmonic kernel in 3-D: the
  // interpolant of least ∫ ‖D³f‖² (Carr et al. use |x|, the biharmonic one; the cubic's zero
  // set bends more smoothly between the band's points). `smoothing` on the diagonal relaxes
  // the fit (the spline of least ∫ ‖D³f‖² + residual² / smoothing).
  const Eigen::Index m = Eigen::Index(c.size());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(m + 4, m + 4);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(m + 4);
  for (Eigen::Index i = 0; i < m; ++i) {
    for (Eigen::Index j = 0; j < i; ++j) {
      const double r = (c[std::size_t(i)] - c[std::size_t(j)]).norm();
      a(i, j) = a(j, i) = r * r * r;
    }
    a(i, i) = smoothing;
    a(i, m) = a(m, i) = 1;
    for (int k = 0; k < 3; ++k)
      a(i, m + 1 + k) = a(m + 1 + k, i) = c[std::size_t(i)](k);
    b(i) = value[std::size_t(i)];
  }
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(a);
  const Eigen::VectorXd x = lu.solve(b);
  // A singular system (coplanar or repeated points) shows as a large residual or non-finite
  // weights: no surface rather than a wrong one.
  if (!x.allFinite() || (a * x - b).norm() > 1e-6 * (b.norm() + 1)) return;
  centers_ = std::move(c);
  weights_ = x.head(m);
  affine_ = x.tail(4);
}

double RimImplicit::value(const Vec3f& x) const {
  if (!ok()) return 0;
  const Eigen::Vector3d q = (x.cast<double>() - center_) / scale_;
  double f = affine_(0) + affine_.tail(3).dot(q);
  for (std::size_t i = 0; i < centers_.size(); ++i) {
    const double r = (q - centers_[i]).norm();
    f += weights_(Eigen::Index(i)) * r * r * r;
  }
  return f * scale_;  // world units: f ≈ signed distance
}

bool RimImplicit::root_along(const Vec3f& origin, const Vec3f& dir, float reach, float step,
                             float& t) const {
  if (!ok() || !(step > 0)) return false;
  auto f = [&](float s) { return value(origin + s * dir); };
  const double f0 = f(0);
  if (f0 == 0) return t = 0, true;
  // Outward in both directions at once: the first sign change found is the nearest root (to
  // within a step).
  float lo = 0, hi = 0;
  double flo = f0, fhi = f0;
  bool found = false;
  double f_prev[2] = {f0, f0};
  for (float s = step; s <= reach + 0.5f * step && !found; s += step) {
    for (int side = 0; side < 2 && !found; ++side) {
      const float at = side == 0 ? s : -s;
      const double fa = f(at);
      // Only where f rises along dir: the sheet facing dir, not a far side or a spurious
      // sheet of the spline's, which cross the line the other way.
      const bool rising = side == 0 ? fa > f_prev[side] : fa < f_prev[side];
      if (((f_prev[side] < 0) != (fa < 0) || fa == 0) && rising)
        lo = side == 0 ? s - step : step - s, flo = f_prev[side], hi = at, fhi = fa, found = true;
      f_prev[side] = fa;
    }
  }
  if (!found) return false;
  for (int i = 0; i < 40 && std::abs(hi - lo) > 1e-3f * step; ++i) {
    const float mid = 0.5f * (lo + hi);
    const double fm = f(mid);
    if ((fm < 0) == (flo < 0))
      lo = mid, flo = fm;
    else
      hi = mid, fhi = fm;
  }
  // The secant point of the last bracket (f is smooth there).
  t = fhi != flo ? float(lo - flo * (hi - lo) / (fhi - flo)) : 0.5f * (lo + hi);
  return true;
}

}  // namespace scanmend
