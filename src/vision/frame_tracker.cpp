// Coarse-to-fine photometric tracking of a frame against a keyframe: SE(3) and affine brightness
// by Levenberg–Marquardt on the Huber-weighted pattern residuals (DSO eqs. 4–5, §4.1 "Frame
// management": initial tracking against the newest keyframe).
#include "vision/photometric.hpp"

#include <algorithm>
#include <cmath>

namespace fednav::vision::detail {

bool is_mature(const KeyframePoint& p, const DirectDepthConfig& config) {
  // σ(idepth)/idepth < threshold  ⇔  info · idepth² > 1/threshold².
  const float r = config.mature_relative_sigma;
  return p.info * p.idepth * p.idepth > 1.0f / (r * r);
}

void sample_reference(const PyramidLevel& level, const Eigen::Vector2f& pixel, std::array<float, kPatternSize>& out) {
  for (int k = 0; k < kPatternSize; ++k) {
    out[k] = level.sample_intensity(pixel.x() + static_cast<float>(kPattern[k][0]),
                                    pixel.y() + static_cast<float>(kPattern[k][1]));
  }
}

std::vector<LevelPoint> level_points(const Keyframe& kf, int level, const DirectDepthConfig& config, int min_points) {
  const auto mature = static_cast<int>(
      std::count_if(kf.points.begin(), kf.points.end(), [&](const KeyframePoint& p) { return is_mature(p, config); }));
  const bool all = mature < min_points;
  const PyramidLevel& L = kf.pyramid.levels[static_cast<std::size_t>(level)];
  std::vector<LevelPoint> out;
  if (level == 0) {
    for (const KeyframePoint& p : kf.points) {
      if (all || is_mature(p, config)) {
        out.push_back({p.pixel.x(), p.pixel.y(), p.ray, p.idepth, p.reference});
      }
    }
    return out;
  }
  // Coarse depth map: information-weighted mean inverse depth of the points in each pixel.
  const float scale = std::ldexp(1.0f, -level);
  std::vector<float> sum(static_cast<std::size_t>(L.width) * L.height, 0.0f), weight(sum.size(), 0.0f);
  for (const KeyframePoint& p : kf.points) {
    if (!all && !is_mature(p, config)) {
      continue;
    }
    const int x = static_cast<int>(std::lround((p.pixel.x() + 0.5f) * scale - 0.5f));
    const int y = static_cast<int>(std::lround((p.pixel.y() + 0.5f) * scale - 0.5f));
    if (x < 0 || y < 0 || x >= L.width || y >= L.height) {
      continue;
    }
    const float w = std::max(p.info * p.idepth * p.idepth, 1.0f);
    const std::size_t i = static_cast<std::size_t>(y) * L.width + x;
    sum[i] += w * p.idepth;
    weight[i] += w;
  }
  const int margin = 3;
  for (int y = margin; y < L.height - margin; ++y) {
    for (int x = margin; x < L.width - margin; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * L.width + x;
      if (weight[i] <= 0) {
        continue;
      }
      LevelPoint q;
      q.x = static_cast<float>(x);
      q.y = static_cast<float>(y);
      q.ray = Eigen::Vector3f((q.x - L.cx) / L.fx, (q.y - L.cy) / L.fy, 1.0f);
      q.idepth = sum[i] / weight[i];
      for (int k = 0; k < kPatternSize; ++k) {
        q.reference[k] = L.at(x + kPattern[k][0], y + kPattern[k][1])[0];
      }
      out.push_back(q);
    }
  }
  return out;
}

namespace {

using Vector8d = Eigen::Matrix<double, 8, 1>;
using Matrix8d = Eigen::Matrix<double, 8, 8>;

struct Evaluation {
  double energy = 0.0;
  double kept_sq = 0.0;  // Σ r² of kept residuals
  int kept = 0;
  int projected = 0;  // pattern residuals whose point projected inside
  int points = 0;
  Matrix8d H = Matrix8d::Zero();
  Vector8d g = Vector8d::Zero();
};

// Per-point sums over the pattern: M = Σ w g gᵀ (2x2), ma = Σ w g J_a, mb = Σ w g J_b, and the
// affine block and gradient terms.
struct PatternSums {
  float m00 = 0, m01 = 0, m11 = 0, ma0 = 0, ma1 = 0, mb0 = 0, mb1 = 0, haa = 0, hab = 0, hbb = 0;
  float gr0 = 0, gr1 = 0, ga = 0, gb = 0;
};

// The pattern residuals of point p projected at (u, v): their energy and counts into `e`, and,
// when `jacobians`, their weighted sums.
PatternSums add_pattern(const LevelPoint& p, const PyramidLevel& cur, float u, float v, float ea, float b,
                        float huber_k, float cutoff, float cutoff_energy, bool jacobians, Evaluation& e) {
  PatternSums m;
  for (int k = 0; k < kPatternSize; ++k) {
    const float pu = u + static_cast<float>(kPattern[k][0]), pv = v + static_cast<float>(kPattern[k][1]);
    ++e.projected;
    const IntensityGradient s = cur.sample(pu, pv);
    const float r = s[0] - (ea * p.reference[k] + b);
    if (std::abs(r) > cutoff) {
      e.energy += cutoff_energy;
      continue;
    }
    float rho = 0, w = 0;
    huber(r, huber_k, rho, w);
    e.energy += rho;
    e.kept_sq += r * r;
    ++e.kept;
    if (!jacobians) {
      continue;
    }
    const float gx = s[1], gy = s[2], ja = -ea * p.reference[k];
    m.m00 += w * gx * gx;
    m.m01 += w * gx * gy;
    m.m11 += w * gy * gy;
    m.ma0 += w * gx * ja;
    m.ma1 += w * gy * ja;
    m.mb0 -= w * gx;
    m.mb1 -= w * gy;
    m.haa += w * ja * ja;
    m.hab -= w * ja;
    m.hbb += w;
    m.gr0 += w * gx * r;
    m.gr1 += w * gy * r;
    m.ga += w * ja * r;
    m.gb -= w * r;
  }
  return m;
}

// A point's share of the normal equations, H += [A M Aᵀ, A ma, A mb; ...], from its pattern sums
// and A = [du/dξ, dv/dξ] (6x2) at its centre (normalised xs, ys; iz = idepth / z), for the left
// perturbation exp(ξ)·T, ξ = [ρ; φ]. Only the upper blocks of the affine columns are filled.
void add_point_equations(const PatternSums& m, float fx, float fy, float xs, float ys, float iz, Evaluation& e) {
  Eigen::Matrix<double, 6, 2> A;
  A.col(0) << fx * iz, 0, -fx * xs * iz, -fx * xs * ys, fx * (1 + xs * xs), -fx * ys;
  A.col(1) << 0, fy * iz, -fy * ys * iz, -fy * (1 + ys * ys), fy * xs * ys, fy * xs;
  Eigen::Matrix2d M;
  M << m.m00, m.m01, m.m01, m.m11;
  e.H.topLeftCorner<6, 6>().noalias() += A * M * A.transpose();
  e.H.block<6, 1>(0, 6).noalias() += A * Eigen::Vector2d(m.ma0, m.ma1);
  e.H.block<6, 1>(0, 7).noalias() += A * Eigen::Vector2d(m.mb0, m.mb1);
  e.H(6, 6) += m.haa;
  e.H(6, 7) += m.hab;
  e.H(7, 7) += m.hbb;
  e.g.head<6>().noalias() += A * Eigen::Vector2d(m.gr0, m.gr1);
  e.g(6) += m.ga;
  e.g(7) += m.gb;
}

// Affine prior towards the keyframe's brightness (a = b = 0): weak, scaled with the residuals;
// completes the symmetric H when `jacobians`.
void add_affine_prior(const Affine& affine, const DirectTrackingConfig& config, bool jacobians, Evaluation& e) {
  const double wa = config.affine_prior * std::max(e.kept, 1) * 1e-2;
  e.energy += wa * (affine.a * affine.a + 1e-4 * affine.b * affine.b);
  if (jacobians) {
    e.H.block<2, 6>(6, 0) = e.H.block<6, 2>(0, 6).transpose();
    e.H(7, 6) = e.H(6, 7);
    e.H(6, 6) += wa;
    e.H(7, 7) += wa * 1e-4;
    e.g(6) += wa * affine.a;
    e.g(7) += wa * 1e-4 * affine.b;
  }
}

// Energy (and, when asked, the normal equations) of the pattern residuals of all points.
// The geometric Jacobian d(u,v)/dξ is evaluated once per point at its centre and shared by the
// pattern (DSO's approximation), so H = A (Σ_p w g_p g_pᵀ) Aᵀ per point.
Evaluation evaluate(const std::vector<LevelPoint>& points, const PyramidLevel& cur, const SE3& T, const Affine& affine,
                    float huber_k, float cutoff, const DirectTrackingConfig& config, bool jacobians) {
  Evaluation e;
  const Eigen::Matrix3f R = T.rotation().matrix().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  const float ea = static_cast<float>(std::exp(affine.a)), b = static_cast<float>(affine.b);
  const float fx = cur.fx, fy = cur.fy, cx = cur.cx, cy = cur.cy;
  const float cutoff_energy = 2.0f * huber_k * cutoff - huber_k * huber_k;
  for (const LevelPoint& p : points) {
    const Eigen::Vector3f pc = R * p.ray + t * p.idepth;  // the point scaled by its inverse depth
    if (pc.z() <= 1e-4f) {
      e.energy += kPatternSize * cutoff_energy;
      continue;
    }
    const float xs = pc.x() / pc.z(), ys = pc.y() / pc.z(), iz = p.idepth / pc.z();
    const float u = fx * xs + cx, v = fy * ys + cy;
    if (!cur.inside(u, v, kPatternMargin)) {
      e.energy += kPatternSize * cutoff_energy;
      continue;
    }
    ++e.points;
    const PatternSums m = add_pattern(p, cur, u, v, ea, b, huber_k, cutoff, cutoff_energy, jacobians, e);
    if (jacobians) add_point_equations(m, fx, fy, xs, ys, iz, e);
  }
  add_affine_prior(affine, config, jacobians, e);
  return e;
}

// The prior on the rotation, w ‖r‖² with r = log(R R_prior⁻¹); under the left perturbation
// exp(φ) R, r moves by ≈ φ (r is small), so its Jacobian is the identity on the φ block.
void add_rotation_prior(Evaluation& e, const SE3& T, const SO3& R_prior, double w) {
  if (!(w > 0.0)) return;
  const Eigen::Vector3d r = (T.rotation() * R_prior.inverse()).log();
  e.energy += w * r.squaredNorm();
  e.H.block<3, 3>(3, 3).diagonal().array() += w;
  e.g.segment<3>(3) += w * r;
}

// Levenberg–Marquardt on one pyramid level (`l` of `levels`) from (T, affine), updated in place;
// returns the evaluation at the result.
Evaluation optimise_level(const std::vector<LevelPoint>& pts, const PyramidLevel& level, int l, int levels,
                          const DirectTrackingConfig& config, const std::optional<SO3>& R_prior, double prior_weight,
                          SE3& T, Affine& affine) {
  const int iterations =
      levels == 1 ? config.iterations_fine
                  : config.iterations_fine + (config.iterations_coarse - config.iterations_fine) * l / (levels - 1);
  float cutoff = config.outlier_threshold * (1.0f + 0.5f * static_cast<float>(l));
  const auto energy = [&](const SE3& pose, const Affine& a) {
    Evaluation e = evaluate(pts, level, pose, a, config.huber_threshold, cutoff, config, true);
    if (R_prior) add_rotation_prior(e, pose, *R_prior, prior_weight);
    return e;
  };
  Evaluation current = energy(T, affine);
  // As DSO: when most residuals are cut off, the cut-off was too tight for this start; widen it.
  for (int repeat = 0; repeat < 2 && current.projected > 0 && current.kept < current.projected / 2; ++repeat) {
    cutoff *= 2.0f;
    current = energy(T, affine);
  }
  double lambda = 1e-3;
  for (int it = 0; it < iterations; ++it) {
    Matrix8d H = current.H;
    H.diagonal() *= (1.0 + lambda);
    H.diagonal().array() += 1e-9;
    const Vector8d delta = -H.ldlt().solve(current.g);
    if (!delta.allFinite()) {
      break;
    }
    const SE3 T_new = SE3::exp(delta.head<6>()) * T;
    const Affine affine_new{affine.a + delta(6), affine.b + delta(7)};
    Evaluation next = energy(T_new, affine_new);
    if (next.energy < current.energy) {
      T = T_new;
      affine = affine_new;
      current = std::move(next);
      lambda = std::max(lambda * 0.5, 1e-6);
    } else {
      lambda *= 4.0;
    }
    if (delta.head<6>().norm() < 1e-5 || lambda > 1e4) {
      break;
    }
  }
  return current;
}

// Σ = σ² c H⁻¹ over the pose and the affine parameters; the pose's marginal is the top-left block
// of the inverse (the Schur complement of the affine block in H). H is the final one at level 0,
// with the affine and rotation priors it holds: they are information the estimate used.
Eigen::Matrix<double, 6, 6> pose_covariance(const Evaluation& e, const DirectTrackingConfig& config) {
  if (e.kept <= 8) return Eigen::Matrix<double, 6, 6>::Zero();
  const double rms_sq = e.kept_sq / (e.kept - 8);  // 8 parameters fitted
  const double sigma_sq = std::max(rms_sq, config.covariance_min_sigma * config.covariance_min_sigma);
  const Eigen::LDLT<Matrix8d> ldlt(e.H);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return Eigen::Matrix<double, 6, 6>::Zero();
  const Matrix8d cov = sigma_sq * std::max(config.residual_correlation, 1.0) * ldlt.solve(Matrix8d::Identity());
  if (!cov.allFinite() || (cov.diagonal().array() <= 0.0).any()) return Eigen::Matrix<double, 6, 6>::Zero();
  return 0.5 * (cov.topLeftCorner<6, 6>() + cov.topLeftCorner<6, 6>().transpose());
}

}  // namespace

TrackResult track_frame(const std::vector<std::vector<LevelPoint>>& points, const ImagePyramid& cur,
                        const SE3& T_cur_kf_guess, const Affine& affine_guess, const DirectTrackingConfig& config,
                        const std::optional<SO3>& R_cur_kf_prior) {
  SE3 T = T_cur_kf_guess;
  Affine affine = affine_guess;
  const int levels = static_cast<int>(std::min(points.size(), cur.levels.size()));
  TrackResult result;
  const double prior_weight =
      config.rotation_prior_sigma > 0.0 ? std::pow(config.photometric_sigma / config.rotation_prior_sigma, 2) : 0.0;
  for (int l = levels - 1; l >= 0; --l) {
    const auto& pts = points[static_cast<std::size_t>(l)];
    if (pts.size() < 8) {
      continue;
    }
    const Evaluation current = optimise_level(pts, cur.levels[static_cast<std::size_t>(l)], l, levels, config,
                                              R_cur_kf_prior, prior_weight, T, affine);
    if (l == 0) {
      result.rms = current.kept > 0 ? std::sqrt(current.kept_sq / current.kept) : 0.0;
      result.points = current.points;
      result.residuals = current.kept;
      result.inlier_ratio = current.projected > 0 ? static_cast<double>(current.kept) / current.projected : 0.0;
      result.covariance = pose_covariance(current, config);
    }
  }
  result.T_cur_kf = T;
  result.affine = affine;
  return result;
}

}  // namespace fednav::vision::detail
