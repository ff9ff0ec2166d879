// DSO's windowed photometric bundle adjustment and marginalisation (photometric_window.hpp).
#include "vision/photometric_window.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace fednav::vision::detail {

namespace {

constexpr Eigen::Index kFrameDim = 8;  // ξ (6), a, b
using Vector10f = Eigen::Matrix<float, 10, 1>;
using Matrix10f = Eigen::Matrix<float, 10, 10>;
using Vector10d = Eigen::Matrix<double, 10, 1>;
using Matrix10d = Eigen::Matrix<double, 10, 10>;
using Matrix16x10d = Eigen::Matrix<double, 16, 10>;

// A (host, target) pair: the relative pose (now, for the residuals, and at the keyframes'
// linearisation points, for the geometric Jacobians: DSO's first-estimate Jacobians, so that the
// prior and the residuals agree on what the energy cannot see — the gauge and the scale) and
// brightness, the map of its relative Jacobian [ξ_th, a_h, b_h, a_t, b_t] to the keyframes'
// variables [ξ_h, a_h, b_h, ξ_t, a_t, b_t], and the normal equations of its residuals in the
// relative variables (mapped once per pair, not per residual).
struct PairTerms {
  Eigen::Matrix3f R, R0;
  Eigen::Vector3f t, t0;
  float ea = 1.0f;  // e^(a_t − a_h)
  float bh = 0.0f, bt = 0.0f;
  Matrix16x10d M = Matrix16x10d::Zero();
  Matrix10d H = Matrix10d::Zero();
  Vector10d b = Vector10d::Zero();
};

PairTerms pair_terms(const Keyframe& host, const Keyframe& target, const SE3& T_host_world0,
                     const SE3& T_target_world0) {
  const SE3 T_th = target.T_world_kf.inverse() * host.T_world_kf;
  const SE3 T_th0 = T_target_world0 * T_host_world0.inverse();
  PairTerms p;
  p.R = T_th.rotation().matrix().cast<float>();
  p.t = T_th.translation().cast<float>();
  p.R0 = T_th0.rotation().matrix().cast<float>();
  p.t0 = T_th0.translation().cast<float>();
  p.ea = static_cast<float>(std::exp(target.brightness.a - host.brightness.a));
  p.bh = static_cast<float>(host.brightness.b);
  p.bt = static_cast<float>(target.brightness.b);
  // T_th = T_t_w · T_h_w⁻¹: exp(ξ_t)·T_t_w moves T_th to exp(ξ_t)·T_th, exp(ξ_h)·T_h_w moves it to
  // T_th·exp(−ξ_h) = exp(−Ad(T_th) ξ_h)·T_th.
  p.M.block<6, 6>(0, 0) = -T_th0.adjoint().transpose();
  p.M(6, 6) = 1.0;
  p.M(7, 7) = 1.0;
  p.M.block<6, 6>(8, 0).setIdentity();
  p.M(14, 8) = 1.0;
  p.M(15, 9) = 1.0;
  return p;
}

// Normal equations of one point seen in one target, in the pair's relative variables and the depth.
struct PointTargetTerms {
  Matrix10f H = Matrix10f::Zero();
  Vector10f b = Vector10f::Zero();
  Vector10f hd = Vector10f::Zero();
  float hdd = 0.0f, bd = 0.0f;
};

}  // namespace

struct PhotometricWindow::Linearisation {
  double energy = 0.0;
  Eigen::MatrixXd H;  // keyframe block (8 per keyframe), before the Schur complement
  Eigen::VectorXd b;
  Eigen::MatrixXd hfd;  // keyframe–depth block, one column per point
  Eigen::VectorXd hdd, bd;
  std::vector<int> kept;  // per point: targets whose residuals were kept
};

PhotometricWindow::PhotometricWindow(const DirectWindowConfig& config, const DirectDepthConfig& depth)
    : config_(config), depth_(depth) {}

void PhotometricWindow::clear() {
  frames_.clear();
  rotation_priors_.clear();
  prior_H_.resize(0, 0);
  prior_b_.resize(0);
}

void PhotometricWindow::add(std::shared_ptr<Keyframe> kf, const std::optional<SO3>& R_prev_new,
                            double rotation_weight) {
  const bool first = frames_.empty();
  if (!first && R_prev_new && rotation_weight > 0.0) {
    rotation_priors_.push_back({frames_.back().kf.get(), kf.get(), *R_prev_new, rotation_weight});
  }
  const SE3 T_kf_world = kf->T_world_kf.inverse();
  const Affine brightness = kf->brightness;
  frames_.push_back({std::move(kf), T_kf_world, brightness, first, true});
  const Eigen::Index d = kFrameDim * static_cast<Eigen::Index>(frames_.size());
  prior_H_.conservativeResizeLike(Eigen::MatrixXd::Zero(d, d));
  prior_b_.conservativeResizeLike(Eigen::VectorXd::Zero(d));
  if (first) {
    prior_H_.diagonal().head<kFrameDim>().setConstant(config_.first_pose_prior);
  }
}

void PhotometricWindow::drop_residuals_into(std::size_t index) { frames_[index].receives = false; }

std::vector<PhotometricWindow::ActivePoint> PhotometricWindow::active_points(bool only_host, std::size_t host) const {
  std::vector<ActivePoint> out;
  const std::size_t n = frames_.size();
  for (std::size_t h = 0; h < n; ++h) {
    if (only_host ? h != host : h + 1 == n) {
      continue;  // the newest keyframe's points are still being filtered
    }
    for (KeyframePoint& p : frames_[h].kf->points) {
      // A point carried over from an older keyframe is that keyframe's point too (unless the
      // oldest has no older keyframe left in the window).
      if (is_mature(p, depth_) && (!p.anchor || h == 0)) {
        out.push_back({h, &p});
      }
    }
  }
  const auto cap = static_cast<std::size_t>(std::max(config_.max_points, 1));
  if (!only_host && out.size() > cap) {
    // An even subsample keeps the spatial spread (the points are in selection order).
    std::vector<ActivePoint> kept;
    kept.reserve(cap);
    for (std::size_t k = 0; k < cap; ++k) kept.push_back(out[k * out.size() / cap]);
    out = std::move(kept);
  }
  return out;
}

PhotometricWindow::Linearisation PhotometricWindow::linearise(const std::vector<ActivePoint>& points,
                                                              bool jacobians) const {
  const std::size_t n = frames_.size();
  const auto np = static_cast<Eigen::Index>(points.size());
  const Eigen::Index d = kFrameDim * static_cast<Eigen::Index>(n);
  Linearisation L;
  L.kept.assign(points.size(), 0);
  if (jacobians) {
    L.H.setZero(d, d);
    L.b.setZero(d);
    L.hfd.setZero(d, np);
    L.hdd.setZero(np);
    L.bd.setZero(np);
  }
  std::vector<PairTerms> pairs(n * n);
  std::vector<bool> used(n * n, false);
  for (std::size_t h = 0; h < n; ++h) {
    for (std::size_t t = 0; t < n; ++t) {
      if (h != t) {
        pairs[h * n + t] = pair_terms(*frames_[h].kf, *frames_[t].kf, linearisation_pose(h), linearisation_pose(t));
      }
    }
  }
  const float k = config_.huber_threshold, c2 = config_.gradient_weight_c * config_.gradient_weight_c;
  const float max_ssd = config_.outlier_threshold * config_.outlier_threshold * kPatternSize;
  // A residual that is out of view or an outlier counts as if at the outlier threshold, so that
  // the energies of two states compare over the same (point, target) pairs.
  const float dropped_energy = kPatternSize * (2.0f * k * config_.outlier_threshold - k * k);
  for (Eigen::Index i = 0; i < np; ++i) {
    const std::size_t h = points[static_cast<std::size_t>(i)].host;
    const KeyframePoint& p = *points[static_cast<std::size_t>(i)].point;
    for (std::size_t t = 0; t < n; ++t) {
      if (t == h || !frames_[t].receives) continue;
      PairTerms& q = pairs[h * n + t];
      const PyramidLevel& level = frames_[t].kf->pyramid.levels[0];
      const Eigen::Vector3f pc = q.R * p.ray + q.t * p.idepth;  // the point scaled by its inverse depth
      if (pc.z() <= 1e-4f) {
        L.energy += dropped_energy;
        continue;
      }
      const float u = level.fx * pc.x() / pc.z() + level.cx, v = level.fy * pc.y() / pc.z() + level.cy;
      if (!level.inside(u, v, kPatternMargin)) {
        L.energy += dropped_energy;
        continue;
      }
      std::array<IntensityGradient, kPatternSize> s;
      std::array<float, kPatternSize> r{};
      float ssd = 0.0f;
      for (int j = 0; j < kPatternSize; ++j) {
        const auto js = static_cast<std::size_t>(j);
        s[js] = level.sample(u + static_cast<float>(kPattern[js][0]), v + static_cast<float>(kPattern[js][1]));
        r[js] = s[js][0] - q.ea * (p.reference[js] - q.bh) - q.bt;
        ssd += r[js] * r[js];
      }
      // d(u, v)/dξ_th at the pattern centre, shared by the pattern (DSO's approximation), and
      // d(u, v)/dd, both at the linearisation point of the poses.
      const Eigen::Vector3f pc0 = q.R0 * p.ray + q.t0 * p.idepth;
      if (ssd > max_ssd || pc0.z() <= 1e-4f) {
        L.energy += dropped_energy;
        continue;
      }
      ++L.kept[static_cast<std::size_t>(i)];
      used[h * n + t] = true;
      const float xs = pc0.x() / pc0.z(), ys = pc0.y() / pc0.z(), iz = p.idepth / pc0.z();
      Eigen::Matrix<float, 6, 2> A;
      A.col(0) << level.fx * iz, 0, -level.fx * xs * iz, -level.fx * xs * ys, level.fx * (1 + xs * xs), -level.fx * ys;
      A.col(1) << 0, level.fy * iz, -level.fy * ys * iz, -level.fy * (1 + ys * ys), level.fy * xs * ys, level.fy * xs;
      const float du_dd = level.fx * (q.t0.x() - xs * q.t0.z()) / pc0.z();
      const float dv_dd = level.fy * (q.t0.y() - ys * q.t0.z()) / pc0.z();
      PointTargetTerms m;
      for (std::size_t j = 0; j < static_cast<std::size_t>(kPatternSize); ++j) {
        const float gx = s[j][1], gy = s[j][2];
        const float wg = c2 / (c2 + gx * gx + gy * gy);  // DSO: edges say less than their gradient suggests
        float rho = 0.0f, wh = 0.0f;
        huber(r[j], k, rho, wh);
        L.energy += wg * rho;
        if (!jacobians) continue;
        const float w = wg * wh, ref = q.ea * (p.reference[j] - q.bh);
        Vector10f J;
        J.head<6>() = A * Eigen::Vector2f(gx, gy);
        J.tail<4>() << ref, q.ea, -ref, -1.0f;  // ∂r/∂(a_h, b_h, a_t, b_t)
        const float jd = gx * du_dd + gy * dv_dd;
        m.H.noalias() += w * J * J.transpose();
        m.b += w * r[j] * J;
        m.hd += w * jd * J;
        m.hdd += w * jd * jd;
        m.bd += w * jd * r[j];
      }
      if (!jacobians) continue;
      q.H += m.H.cast<double>();
      q.b += m.b.cast<double>();
      const Eigen::Matrix<double, 16, 1> hd = q.M * m.hd.cast<double>();
      L.hfd.col(i).segment<kFrameDim>(kFrameDim * static_cast<Eigen::Index>(h)) += hd.head<kFrameDim>();
      L.hfd.col(i).segment<kFrameDim>(kFrameDim * static_cast<Eigen::Index>(t)) += hd.tail<kFrameDim>();
      L.hdd(i) += m.hdd;
      L.bd(i) += m.bd;
    }
  }
  if (!jacobians) return L;
  for (std::size_t h = 0; h < n; ++h) {
    for (std::size_t t = 0; t < n; ++t) {
      if (!used[h * n + t]) continue;
      const PairTerms& q = pairs[h * n + t];
      const Eigen::Matrix<double, 16, 16> H = q.M * q.H * q.M.transpose();
      const Eigen::Matrix<double, 16, 1> b = q.M * q.b;
      const Eigen::Index ih = kFrameDim * static_cast<Eigen::Index>(h), it = kFrameDim * static_cast<Eigen::Index>(t);
      L.H.block<kFrameDim, kFrameDim>(ih, ih) += H.topLeftCorner<kFrameDim, kFrameDim>();
      L.H.block<kFrameDim, kFrameDim>(ih, it) += H.topRightCorner<kFrameDim, kFrameDim>();
      L.H.block<kFrameDim, kFrameDim>(it, ih) += H.bottomLeftCorner<kFrameDim, kFrameDim>();
      L.H.block<kFrameDim, kFrameDim>(it, it) += H.bottomRightCorner<kFrameDim, kFrameDim>();
      L.b.segment<kFrameDim>(ih) += b.head<kFrameDim>();
      L.b.segment<kFrameDim>(it) += b.tail<kFrameDim>();
    }
  }
  return L;
}

SE3 PhotometricWindow::linearisation_pose(std::size_t i) const {
  return frames_[i].in_prior ? frames_[i].T_kf_world0 : frames_[i].kf->T_world_kf.inverse();
}

Eigen::VectorXd PhotometricWindow::prior_delta() const {
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(kFrameDim * static_cast<Eigen::Index>(frames_.size()));
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    const Frame& f = frames_[i];
    if (!f.in_prior) continue;  // linearised where it is
    const Eigen::Index o = kFrameDim * static_cast<Eigen::Index>(i);
    delta.segment<6>(o) = (f.kf->T_world_kf.inverse() * f.T_kf_world0.inverse()).log();
    delta(o + 6) = f.kf->brightness.a - f.brightness0.a;
    delta(o + 7) = f.kf->brightness.b - f.brightness0.b;
  }
  return delta;
}

double PhotometricWindow::prior_energy(const Eigen::VectorXd& delta) const {
  // E = δᵀ H δ + 2 bᵀ δ (the residual energies are Σ r², their normal equations J ᵀJ and Jᵀr).
  return delta.dot(prior_H_ * delta) + 2.0 * prior_b_.dot(delta);
}

void PhotometricWindow::apply_step(const Eigen::VectorXd& dx) {
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    Keyframe& kf = *frames_[i].kf;
    const Eigen::Index o = kFrameDim * static_cast<Eigen::Index>(i);
    // T_kf_world ← exp(ξ)·T_kf_world, i.e. T_world_kf ← T_world_kf·exp(−ξ).
    kf.T_world_kf = kf.T_world_kf * SE3::exp(-dx.segment<6>(o));
    kf.brightness.a += dx(o + 6);
    kf.brightness.b += dx(o + 7);
  }
}

std::size_t PhotometricWindow::index_of(const Keyframe* kf) const {
  const auto it = std::find_if(frames_.begin(), frames_.end(), [&](const Frame& f) { return f.kf.get() == kf; });
  return static_cast<std::size_t>(it - frames_.begin());
}

double PhotometricWindow::add_rotation_priors(Eigen::MatrixXd* H, Eigen::VectorXd* b, const Keyframe* only) const {
  double energy = 0.0;
  for (const RotationPrior& p : rotation_priors_) {
    if (only != nullptr && p.a != only && p.b != only) continue;
    const SO3 R_ab = p.a->T_world_kf.rotation().inverse() * p.b->T_world_kf.rotation();  // R_a R_b⁻¹ of T_kf_world
    const Eigen::Vector3d r = (R_ab * p.R_ab.inverse()).log();
    energy += p.weight * r.squaredNorm();
    if (H == nullptr) continue;
    // Left increments exp(φ_a) R_a, exp(φ_b) R_b move r by ≈ φ_a − R_ab φ_b (r is small).
    const Eigen::Index ia = kFrameDim * static_cast<Eigen::Index>(index_of(p.a)) + 3;
    const Eigen::Index ib = kFrameDim * static_cast<Eigen::Index>(index_of(p.b)) + 3;
    const Eigen::Matrix3d Jb = -R_ab.matrix();
    H->block<3, 3>(ia, ia).diagonal().array() += p.weight;
    H->block<3, 3>(ia, ib) += p.weight * Jb;
    H->block<3, 3>(ib, ia) += p.weight * Jb.transpose();
    H->block<3, 3>(ib, ib) += p.weight * Jb.transpose() * Jb;
    b->segment<3>(ia) += p.weight * r;
    b->segment<3>(ib) += p.weight * Jb.transpose() * r;
  }
  return energy;
}

double PhotometricWindow::energy() const {
  return linearise(active_points(false, 0), false).energy + prior_energy(prior_delta()) +
         add_rotation_priors(nullptr, nullptr);
}

namespace {

// The depth block eliminated (Schur complement, DSO eq. 16) with the depths damped by (1 + λ):
// H' = H − H_fd H_dd⁻¹ H_df, b' = b − H_fd H_dd⁻¹ b_d.
void schur_on_depths(const Eigen::MatrixXd& hfd, const Eigen::VectorXd& hdd_damped, const Eigen::VectorXd& bd,
                     Eigen::MatrixXd& H, Eigen::VectorXd& b) {
  const Eigen::VectorXd inv = hdd_damped.cwiseInverse();
  H.noalias() -= hfd * inv.asDiagonal() * hfd.transpose();
  b.noalias() -= hfd * inv.cwiseProduct(bd);
}

}  // namespace

WindowResult PhotometricWindow::optimise(int iterations) {
  WindowResult result;
  const std::vector<ActivePoint> points = active_points(false, 0);
  result.points = static_cast<int>(points.size());
  Linearisation lin = linearise(points, true);
  lin.energy += add_rotation_priors(&lin.H, &lin.b);
  Eigen::VectorXd delta = prior_delta();
  double energy = lin.energy + prior_energy(delta);
  result.energy_before = energy;
  double lambda = 1e-4;
  std::vector<SE3> poses(frames_.size());
  std::vector<Affine> brightness(frames_.size());
  std::vector<float> depths(points.size());
  for (int it = 0; it < iterations && !points.empty() && frames_.size() >= 2; ++it) {
    const Eigen::VectorXd hdd = lin.hdd * (1.0 + lambda) + Eigen::VectorXd::Constant(lin.hdd.size(), 1e-6);
    Eigen::MatrixXd H = lin.H + prior_H_;
    Eigen::VectorXd b = lin.b + prior_b_ + prior_H_ * delta;
    schur_on_depths(lin.hfd, hdd, lin.bd, H, b);
    H.diagonal() *= 1.0 + lambda;
    H.diagonal().array() += 1e-9;
    const Eigen::VectorXd dx = H.ldlt().solve(-b);
    if (!dx.allFinite()) break;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      poses[i] = frames_[i].kf->T_world_kf;
      brightness[i] = frames_[i].kf->brightness;
    }
    apply_step(dx);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      float& d = points[i].point->idepth;
      depths[i] = d;
      const auto step = static_cast<float>(-(lin.bd(ii) + lin.hfd.col(ii).dot(dx)) / hdd(ii));
      d = d + step > 1e-4f ? d + step : 0.5f * d;  // back-substitution, kept in front of the camera
    }
    Linearisation next = linearise(points, true);
    next.energy += add_rotation_priors(&next.H, &next.b);
    const Eigen::VectorXd next_delta = prior_delta();
    const double next_energy = next.energy + prior_energy(next_delta);
    if (next_energy < energy) {
      lin = std::move(next);
      delta = next_delta;
      energy = next_energy;
      lambda = std::max(lambda * 0.5, 1e-6);
      ++result.iterations;
    } else {
      for (std::size_t i = 0; i < frames_.size(); ++i) {
        frames_[i].kf->T_world_kf = poses[i];
        frames_[i].kf->brightness = brightness[i];
      }
      for (std::size_t i = 0; i < points.size(); ++i) points[i].point->idepth = depths[i];
      lambda *= 4.0;
    }
  }
  result.energy_after = energy;
  // Points no keyframe sees any more (out of view or outliers everywhere) leave (DSO drops them).
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (lin.kept[i] == 0) points[i].point->failures = 1 << 20;
  }
  for (std::size_t h = 0; h + 1 < frames_.size(); ++h) {
    std::erase_if(frames_[h].kf->points, [](const KeyframePoint& p) { return p.failures >= 1 << 20; });
  }
  return result;
}

void PhotometricWindow::marginalise(std::size_t index) {
  drop_residuals_into(index);
  // The keyframes that enter the prior now are linearised where they are, from now on.
  for (Frame& f : frames_) {
    if (f.in_prior) continue;
    f.T_kf_world0 = f.kf->T_world_kf.inverse();
    f.brightness0 = f.kf->brightness;
    f.in_prior = true;
  }
  const std::vector<ActivePoint> points = active_points(true, index);
  const Linearisation lin = linearise(points, true);
  Eigen::MatrixXd H = lin.H;
  Eigen::VectorXd b = lin.b;
  // The rotation priors on the keyframe go into the prior with it.
  const Keyframe* leaving = frames_[index].kf.get();
  (void)add_rotation_priors(&H, &b, leaving);
  std::erase_if(rotation_priors_, [&](const RotationPrior& p) { return p.a == leaving || p.b == leaving; });
  if (!points.empty()) {
    const Eigen::VectorXd hdd = lin.hdd + Eigen::VectorXd::Constant(lin.hdd.size(), 1e-6);
    schur_on_depths(lin.hfd, hdd, lin.bd, H, b);
  }
  // The new terms as a quadratic in δ from the linearisation points (their gradient b is at the
  // current δ_c: b − H δ_c at δ = 0), added to the old prior, which is one already.
  b -= H * prior_delta();
  H += prior_H_;
  b += prior_b_;
  const Eigen::Index d = H.rows(), m = kFrameDim * static_cast<Eigen::Index>(index), k = d - kFrameDim;
  const auto keep = [&](Eigen::Index j) { return j < m ? j : j + kFrameDim; };
  Eigen::MatrixXd Hkk(k, k), Hkm(k, kFrameDim);
  Eigen::VectorXd bk(k);
  for (Eigen::Index r = 0; r < k; ++r) {
    bk(r) = b(keep(r));
    Hkm.row(r) = H.block(keep(r), m, 1, kFrameDim);
    for (Eigen::Index c = 0; c < k; ++c) Hkk(r, c) = H(keep(r), keep(c));
  }
  Eigen::Matrix<double, kFrameDim, kFrameDim> Hmm = H.block<kFrameDim, kFrameDim>(m, m);
  Hmm.diagonal().array() += 1e-9;
  const Eigen::LDLT<Eigen::Matrix<double, kFrameDim, kFrameDim>> Hmm_ldlt(Hmm);
  // Eliminating the keyframe (DSO eq. 17): H_kk − H_km H_mm⁻¹ H_mk, b_k − H_km H_mm⁻¹ b_m.
  const Eigen::MatrixXd Hmm_inv_Hmk = Hmm_ldlt.solve(Hkm.transpose());
  prior_H_ = Hkk - Hkm * Hmm_inv_Hmk;
  prior_H_ = 0.5 * (prior_H_ + prior_H_.transpose()).eval();
  prior_b_ = bk - Hmm_inv_Hmk.transpose() * b.segment<kFrameDim>(m);
  frames_.erase(frames_.begin() + static_cast<std::ptrdiff_t>(index));
}

std::vector<std::size_t> PhotometricWindow::frames_to_leave() const {
  std::vector<std::size_t> out;
  const std::size_t n = frames_.size();
  const Keyframe& newest = *frames_.back().kf;
  const PyramidLevel& level = newest.pyramid.levels[0];
  for (std::size_t i = 0; i + 2 < n; ++i) {
    const Keyframe& kf = *frames_[i].kf;
    const SE3 T = newest.T_world_kf.inverse() * kf.T_world_kf;
    const Eigen::Matrix3f R = T.rotation().matrix().cast<float>();
    const Eigen::Vector3f t = T.translation().cast<float>();
    int seen = 0, total = 0;
    for (const KeyframePoint& p : kf.points) {
      if (!is_mature(p, depth_)) continue;
      ++total;
      const Eigen::Vector3f pc = R * p.ray + t * p.idepth;
      if (pc.z() > 1e-4f &&
          level.inside(level.fx * pc.x() / pc.z() + level.cx, level.fy * pc.y() / pc.z() + level.cy, kPatternMargin)) {
        ++seen;
      }
    }
    const bool out_of_view = total > 0 && seen < config_.min_visible_share * total;
    if (out_of_view || std::abs(kf.brightness.a - newest.brightness.a) > config_.max_brightness_change) {
      out.push_back(i);
    }
  }
  return out;
}

void PhotometricWindow::marginalise_old() {
  const std::vector<std::size_t> leave = frames_to_leave();
  for (auto it = leave.rbegin(); it != leave.rend(); ++it) marginalise(*it);
  const auto max_frames = static_cast<std::size_t>(std::max(config_.max_keyframes, 2));
  while (frames_.size() > max_frames) {
    // DSO's distance score: far from the newest keyframe and close to the others → leaves.
    const std::size_t n = frames_.size();
    const auto distance = [&](std::size_t i, std::size_t j) {
      return (frames_[i].kf->T_world_kf.translation() - frames_[j].kf->T_world_kf.translation()).norm();
    };
    std::size_t worst = 0;
    double worst_score = -1.0;
    for (std::size_t i = 0; i + 2 < n; ++i) {
      double score = 0.0;
      for (std::size_t j = 0; j + 1 < n; ++j) {
        if (j != i) score += 1.0 / (1e-5 + distance(i, j));
      }
      score *= std::sqrt(distance(i, n - 1));
      if (score > worst_score) {
        worst_score = score;
        worst = i;
      }
    }
    marginalise(worst);
  }
}

}  // namespace fednav::vision::detail
