// Monocular initialisation: the pose of the newest frame, its affine brightness and the inverse
// depths of all first-keyframe points, estimated jointly (the idea of DSO's CoarseInitializer).
// The depths enter the normal equations as a block-diagonal part that the Schur complement
// eliminates: H_s = H_pp − Σ_i h_pi h_piᵀ / h_ii, g_s = g_p − Σ_i h_pi g_i / h_ii.
#include "vision/photometric.hpp"

#include <fednav/core/order_statistics.hpp>

#include <algorithm>
#include <cmath>
#include <utility>

namespace fednav::vision::detail {

namespace {

using Vector8d = Eigen::Matrix<double, 8, 1>;
using Matrix8d = Eigen::Matrix<double, 8, 8>;

struct PointTerms {
  double hdd = 0, gd = 0;
  Vector8d hpd = Vector8d::Zero();
  double sq = 0;  // Σ r² of the kept residuals
  int kept = 0;
};

struct JointSystem {
  double energy = 0;
  Matrix8d Hpp = Matrix8d::Zero();
  Vector8d gp = Vector8d::Zero();
  std::vector<PointTerms> terms;
};

// Pattern references of the keyframe points at one level (their pixels scaled to the level).
std::vector<std::array<float, kPatternSize>> references_at(const Keyframe& kf, int level) {
  const PyramidLevel& L = kf.pyramid.levels[static_cast<std::size_t>(level)];
  const float s = std::ldexp(1.0f, -level);
  std::vector<std::array<float, kPatternSize>> refs(kf.points.size());
  for (std::size_t i = 0; i < kf.points.size(); ++i) {
    const Eigen::Vector2f q((kf.points[i].pixel.array() + 0.5f) * s - 0.5f);
    if (L.inside(q.x(), q.y(), kPatternMargin)) {
      sample_reference(L, q, refs[i]);
    } else {
      refs[i].fill(-1.0f);  // marks "not usable at this level"
    }
  }
  return refs;
}

// A keyframe point projected into the current frame: pixel (u, v), normalised coordinates (xs,
// ys), iz = idepth / z, and the pixel's derivatives by the inverse depth.
struct PointProjection {
  float u, v, xs, ys, iz;
  double du_dd, dv_dd;
};

// The pattern residuals of one projected point (references `ref`): Huber energy into `sys`, their
// Jacobians into the pose–affine block Hpp, gp and the point's own terms `pt`.
void add_pattern(const std::array<float, kPatternSize>& ref, const PyramidLevel& cur, const PointProjection& q,
                 float ea, float b, float k, float cutoff, float cutoff_energy, PointTerms& pt, JointSystem& sys) {
  Eigen::Matrix<double, 6, 2> A;
  A.col(0) << cur.fx * q.iz, 0, -cur.fx * q.xs * q.iz, -cur.fx * q.xs * q.ys, cur.fx * (1 + q.xs * q.xs),
      -cur.fx * q.ys;
  A.col(1) << 0, cur.fy * q.iz, -cur.fy * q.ys * q.iz, -cur.fy * (1 + q.ys * q.ys), cur.fy * q.xs * q.ys, cur.fy * q.xs;
  for (int p = 0; p < kPatternSize; ++p) {
    const IntensityGradient s =
        cur.sample(q.u + static_cast<float>(kPattern[p][0]), q.v + static_cast<float>(kPattern[p][1]));
    const float r = s[0] - (ea * ref[p] + b);
    const float ar = std::abs(r);
    if (ar > cutoff) {
      sys.energy += cutoff_energy;
      continue;
    }
    const float w = ar <= k ? 1.0f : k / ar;
    sys.energy += ar <= k ? r * r : 2.0f * k * ar - k * k;
    pt.sq += r * r;
    ++pt.kept;
    Vector8d J;
    J.head<6>() = A * Eigen::Vector2d(s[1], s[2]);
    J(6) = -ea * ref[p];
    J(7) = -1.0;
    const double jd = s[1] * q.du_dd + s[2] * q.dv_dd;
    sys.Hpp.noalias() += w * J * J.transpose();
    sys.gp.noalias() += w * r * J;
    pt.hpd.noalias() += w * jd * J;
    pt.hdd += w * jd * jd;
    pt.gd += w * jd * r;
  }
}

// Weak affine prior, as in tracking.
void add_affine_prior(const Affine& affine, JointSystem& sys) {
  sys.Hpp(6, 6) += 1e3;
  sys.gp(6) += 1e3 * affine.a;
  sys.energy += 1e3 * affine.a * affine.a;
  sys.Hpp(7, 7) += 1e-1;
  sys.gp(7) += 1e-1 * affine.b;
  sys.energy += 1e-1 * affine.b * affine.b;
}

JointSystem evaluate(const Keyframe& kf, const std::vector<std::array<float, kPatternSize>>& refs,
                     const std::vector<float>& idepth, const PyramidLevel& cur, const SE3& T, const Affine& affine,
                     double alpha, const DirectTrackingConfig& config) {
  JointSystem sys;
  sys.terms.resize(kf.points.size());
  const Eigen::Matrix3f R = T.rotation().matrix().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  const float ea = static_cast<float>(std::exp(affine.a)), b = static_cast<float>(affine.b);
  const float k = config.huber_threshold, cutoff = 2.0f * config.outlier_threshold;
  const float cutoff_energy = 2.0f * k * cutoff - k * k;
  for (std::size_t i = 0; i < kf.points.size(); ++i) {
    PointTerms& pt = sys.terms[i];
    // Regulariser towards idepth 1 (the initial guess): keeps unobserved depths and the scale fixed.
    pt.hdd = alpha;
    pt.gd = alpha * (idepth[i] - 1.0);
    sys.energy += alpha * (idepth[i] - 1.0) * (idepth[i] - 1.0);
    if (refs[i][0] < 0) {
      continue;
    }
    const float d = idepth[i];
    const Eigen::Vector3f pc = R * kf.points[i].ray + t * d;
    if (pc.z() <= 1e-4f) {
      sys.energy += kPatternSize * cutoff_energy;
      continue;
    }
    const float xs = pc.x() / pc.z(), ys = pc.y() / pc.z(), iz = d / pc.z();
    const float u = cur.fx * xs + cur.cx, v = cur.fy * ys + cur.cy;
    if (!cur.inside(u, v, kPatternMargin)) {
      sys.energy += kPatternSize * cutoff_energy;
      continue;
    }
    const PointProjection q{
        u, v, xs, ys, iz, cur.fx * (t.x() - xs * t.z()) / pc.z(), cur.fy * (t.y() - ys * t.z()) / pc.z()};
    add_pattern(refs[i], cur, q, ea, b, k, cutoff, cutoff_energy, pt, sys);
  }
  add_affine_prior(affine, sys);
  return sys;
}

// The pose–affine step of damped Gauss–Newton (λ) with the inverse depths eliminated: the Schur
// complement Hs = Hpp − Σ hpd hpdᵀ / hdd, gs = gp − Σ hpd gd / hdd, and dp = −Hs⁻¹ gs.
Vector8d pose_step(const JointSystem& sys, double lambda) {
  Matrix8d Hs = sys.Hpp;
  Hs.diagonal() *= (1.0 + lambda);
  Vector8d gs = sys.gp;
  for (const PointTerms& pt : sys.terms) {
    const double hdd = pt.hdd * (1.0 + lambda) + 1e-9;
    Hs.noalias() -= pt.hpd * pt.hpd.transpose() / hdd;
    gs.noalias() -= pt.hpd * (pt.gd / hdd);
  }
  Hs.diagonal().array() += 1e-9;
  return -Hs.ldlt().solve(gs);
}

// The inverse depths after the pose step dp (back-substitution), clamped to [1e-3, 50].
std::vector<float> depth_step(const JointSystem& sys, const std::vector<float>& idepth, const Vector8d& dp,
                              double lambda) {
  std::vector<float> out(idepth.size());
  for (std::size_t i = 0; i < idepth.size(); ++i) {
    const PointTerms& pt = sys.terms[i];
    const double dd = -(pt.gd + pt.hpd.dot(dp)) / (pt.hdd * (1.0 + lambda) + 1e-9);
    out[i] = std::clamp(static_cast<float>(idepth[i] + dd), 1e-3f, 50.0f);
  }
  return out;
}

// The estimated inverse depths into the keyframe, with their information (the data's share of the
// Hessian, without the prior α); the residual statistics into `step`.
void store_depths(const JointSystem& sys, const std::vector<float>& idepth, double alpha,
                  const DirectTrackingConfig& tracking, const DirectDepthConfig& depth, Keyframe& kf, InitStep& step) {
  double sq = 0;
  int kept = 0;
  const float sigma2 = depth.intensity_sigma * depth.intensity_sigma;
  for (std::size_t i = 0; i < kf.points.size(); ++i) {
    const PointTerms& pt = sys.terms[i];
    kf.points[i].idepth = idepth[i];
    kf.points[i].info = static_cast<float>(std::max(0.0, pt.hdd - alpha)) / sigma2;
    sq += pt.sq;
    kept += pt.kept;
    if (pt.kept >= kPatternSize / 2 && std::sqrt(pt.sq / pt.kept) < tracking.outlier_threshold) {
      ++step.good_points;
    }
  }
  step.rms = kept > 0 ? std::sqrt(sq / kept) : 0.0;
}

}  // namespace

InitStep initialise_step(Keyframe& kf, const ImagePyramid& cur, const SE3& T_cur_kf_guess, const Affine& affine_guess,
                         const DirectTrackingConfig& tracking, const DirectInitConfig& init,
                         const DirectDepthConfig& depth) {
  SE3 T = T_cur_kf_guess;
  Affine affine = affine_guess;
  std::vector<float> idepth(kf.points.size());
  for (std::size_t i = 0; i < idepth.size(); ++i) {
    idepth[i] = kf.points[i].idepth;
  }
  const int levels =
      std::min<int>({3, static_cast<int>(cur.levels.size()), static_cast<int>(kf.pyramid.levels.size())});
  // Before the baseline is large enough the depths are held near 1; afterwards only lightly.
  const double parallax_before = T.translation().norm() * upper_median(idepth, 1.0f);
  const double alpha = parallax_before < init.min_parallax ? init.depth_prior_weight : 1e-2 * init.depth_prior_weight;
  JointSystem sys;
  for (int l = levels - 1; l >= 0; --l) {
    const auto refs = references_at(kf, l);
    const PyramidLevel& level = cur.levels[static_cast<std::size_t>(l)];
    sys = evaluate(kf, refs, idepth, level, T, affine, alpha, tracking);
    double lambda = 1e-2;
    for (int it = 0; it < (l == 0 ? 5 : 4); ++it) {
      const Vector8d dp = pose_step(sys, lambda);
      if (!dp.allFinite()) {
        break;
      }
      std::vector<float> idepth_new = depth_step(sys, idepth, dp, lambda);
      const SE3 T_new = SE3::exp(dp.head<6>()) * T;
      const Affine affine_new{affine.a + dp(6), affine.b + dp(7)};
      JointSystem next = evaluate(kf, refs, idepth_new, level, T_new, affine_new, alpha, tracking);
      if (next.energy < sys.energy) {
        T = T_new;
        affine = affine_new;
        idepth.swap(idepth_new);
        sys = std::move(next);
        lambda = std::max(lambda * 0.5, 1e-6);
      } else {
        lambda *= 4.0;
      }
      if (dp.head<6>().norm() < 1e-6) {
        break;
      }
    }
  }
  InitStep step;
  step.T_cur_kf = T;
  step.affine = affine;
  store_depths(sys, idepth, alpha, tracking, depth, kf, step);
  step.parallax = T.translation().norm() * upper_median(idepth, 1.0f);
  return step;
}

}  // namespace fednav::vision::detail
