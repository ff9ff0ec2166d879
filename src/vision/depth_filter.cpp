// Inverse-depth filter of keyframe points (the depth update of DSO's immature points, §4.1
// "Candidate point tracking", in information form): an epipolar search over ±2σ while a point is
// immature, then Gauss–Newton on its photometric error; each measurement is fused with the prior.
#include "vision/photometric.hpp"

#include <fednav/core/order_statistics.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace fednav::vision::detail {

namespace {

struct Projection {
  float u = 0, v = 0, du_dd = 0, dv_dd = 0;
  bool ok = false;
};

Projection project(const Eigen::Matrix3f& R, const Eigen::Vector3f& t, const KeyframePoint& p, float d,
                   const PyramidLevel& cur) {
  Projection out;
  const Eigen::Vector3f pc = R * p.ray + t * d;
  if (pc.z() <= 1e-4f) {
    return out;
  }
  const float xs = pc.x() / pc.z(), ys = pc.y() / pc.z();
  out.u = cur.fx * xs + cur.cx;
  out.v = cur.fy * ys + cur.cy;
  out.du_dd = cur.fx * (t.x() - xs * t.z()) / pc.z();
  out.dv_dd = cur.fy * (t.y() - ys * t.z()) / pc.z();
  out.ok = cur.inside(out.u, out.v, kPatternMargin);
  return out;
}

// Sum of squared pattern residuals at a projection (no robust weight: the search compares shapes).
float pattern_ssd(const KeyframePoint& p, const Projection& q, const PyramidLevel& cur, float ea, float b) {
  float ssd = 0;
  for (int k = 0; k < kPatternSize; ++k) {
    const float r =
        cur.sample_intensity(q.u + static_cast<float>(kPattern[k][0]), q.v + static_cast<float>(kPattern[k][1])) -
        (ea * p.reference[k] + b);
    ssd += r * r;
  }
  return ssd;
}

// What a measurement of one frame needs: the frame, the keyframe-to-frame motion, the affine
// brightness (e^a, b) and the limits of the search.
struct MeasureContext {
  const PyramidLevel& cur;
  Eigen::Matrix3f R;
  Eigen::Vector3f t;
  float ea = 1.0f, b = 0.0f;
  float max_ssd = 0.0f;
  float max_idepth = 0.0f;
  const DirectDepthConfig& config;
};

enum class SearchOutcome { found, skipped, failed };

// Epipolar search over [d − 2σ, d + 2σ], uniform in inverse depth: the best unique match in `d`;
// skipped when the line is out of view, too short or ambiguous, failed when no sample matches.
SearchOutcome epipolar_search(const MeasureContext& m, const KeyframePoint& p, float sigma, float& d) {
  const float d_min = std::max(1e-4f, d - 2 * sigma), d_max = std::min(m.max_idepth, d + 2 * sigma);
  const Projection a = project(m.R, m.t, p, d_min, m.cur), c = project(m.R, m.t, p, d_max, m.cur);
  if (!a.ok && !c.ok) {
    return SearchOutcome::skipped;
  }
  const float length = std::hypot(c.u - a.u, c.v - a.v);
  if (length < 1.0f) {
    return SearchOutcome::skipped;  // no parallax yet: nothing to learn
  }
  const int steps = std::clamp(static_cast<int>(std::ceil(length)), 2, m.config.max_search_steps);
  std::vector<float> ssd(static_cast<std::size_t>(steps) + 1, std::numeric_limits<float>::infinity());
  int best = -1;
  for (int s = 0; s <= steps; ++s) {
    const float ds = d_min + (d_max - d_min) * static_cast<float>(s) / static_cast<float>(steps);
    const Projection q = project(m.R, m.t, p, ds, m.cur);
    if (!q.ok) {
      continue;
    }
    ssd[static_cast<std::size_t>(s)] = pattern_ssd(p, q, m.cur, m.ea, m.b);
    if (best < 0 || ssd[static_cast<std::size_t>(s)] < ssd[static_cast<std::size_t>(best)]) {
      best = s;
    }
  }
  if (best < 0 || ssd[static_cast<std::size_t>(best)] > m.max_ssd) {
    return SearchOutcome::failed;
  }
  // Unique: no other minimum (2 samples away) nearly as good.
  float second = std::numeric_limits<float>::infinity();
  for (int s = 0; s <= steps; ++s) {
    if (std::abs(s - best) > 2) {
      second = std::min(second, ssd[static_cast<std::size_t>(s)]);
    }
  }
  if (second < 1.5f * ssd[static_cast<std::size_t>(best)] + 1.0f * kPatternSize) {
    return SearchOutcome::skipped;  // ambiguous along the line (repeated texture, edge along the epipolar line)
  }
  d = d_min + (d_max - d_min) * static_cast<float>(best) / static_cast<float>(steps);
  return SearchOutcome::found;
}

// Gauss–Newton on the inverse depth alone: the refined d, its Hessian and the pattern's SSD there;
// ok is false when the point leaves the view or the Hessian vanishes.
struct DepthFit {
  bool ok = true;
  float d = 0, hdd = 0, ssd = 0;
};

DepthFit refine_idepth(const MeasureContext& m, const KeyframePoint& p, float d) {
  DepthFit f;
  f.d = d;
  for (int it = 0; it < 3; ++it) {
    const Projection q = project(m.R, m.t, p, f.d, m.cur);
    if (!q.ok) {
      f.ok = false;
      return f;
    }
    float g = 0;
    f.hdd = 0;
    f.ssd = 0;
    for (int k = 0; k < kPatternSize; ++k) {
      const IntensityGradient s =
          m.cur.sample(q.u + static_cast<float>(kPattern[k][0]), q.v + static_cast<float>(kPattern[k][1]));
      const float r = s[0] - (m.ea * p.reference[k] + m.b);
      const float jd = s[1] * q.du_dd + s[2] * q.dv_dd;
      const float w = std::abs(r) < m.config.max_search_rms ? 1.0f : m.config.max_search_rms / std::abs(r);
      f.hdd += w * jd * jd;
      g += w * jd * r;
      f.ssd += r * r;
    }
    if (f.hdd < 1e-6f) {
      f.ok = false;
      return f;
    }
    // A step of at most one pixel along the line.
    const float pixels_per_idepth = std::hypot(q.du_dd, q.dv_dd);
    const float max_step = pixels_per_idepth > 1e-6f ? 1.0f / pixels_per_idepth : 0.0f;
    f.d = std::clamp(f.d - std::clamp(g / f.hdd, -max_step, max_step), 1e-4f, m.max_idepth);
  }
  return f;
}

// This frame's measurement of point p: its inverse depth and information (0: none). Counts the
// point's failures (reset by a good match).
void measure_point(const MeasureContext& m, KeyframePoint& p, float& measured, float& measured_info) {
  const float sigma = p.info > 0 ? 1.0f / std::sqrt(p.info) : m.max_idepth;
  float d = p.idepth;
  if (!is_mature(p, m.config)) {
    const SearchOutcome o = epipolar_search(m, p, sigma, d);
    if (o == SearchOutcome::failed) ++p.failures;
    if (o != SearchOutcome::found) return;
  }
  // From the search result or the current estimate.
  const DepthFit f = refine_idepth(m, p, d);
  if (!f.ok) {
    return;
  }
  if (f.ssd > m.max_ssd) {
    ++p.failures;
    return;
  }
  p.failures = 0;
  measured = f.d;
  measured_info = f.hdd / (m.config.intensity_sigma * m.config.intensity_sigma);
}

// The scale anchor: how much longer the anchors say this frame's translation is. Only
// measurements that fix the depth to better than the maturity threshold take part (a short
// baseline says little), judged at the anchor's own depth: judged at the measured one, large
// measured inverse depths would pass more often and bias the median upward (the map then grows
// instead — 40x over 80 s on the simulated zigzag). Too few of them leave the scale alone (1).
double anchor_scale(const Keyframe& kf, const std::vector<float>& measured, const std::vector<float>& measured_info,
                    const DirectDepthConfig& config) {
  constexpr std::size_t kMinAnchors = 20;
  const float min_relative_info = 1.0f / (config.mature_relative_sigma * config.mature_relative_sigma);
  std::vector<float> ratios;
  for (std::size_t i = 0; i < kf.points.size(); ++i) {
    const KeyframePoint& p = kf.points[i];
    if (p.anchor && measured_info[i] * p.idepth * p.idepth > min_relative_info) {
      ratios.push_back(measured[i] / p.idepth);
    }
  }
  return ratios.size() >= kMinAnchors ? upper_median(std::move(ratios), 1.0f) : 1.0;
}

}  // namespace

DepthUpdate update_depths(Keyframe& kf, const PyramidLevel& cur, const SE3& T_cur_kf, const Affine& affine,
                          const DirectDepthConfig& config) {
  std::vector<float> depths;
  for (const KeyframePoint& p : kf.points) {
    depths.push_back(p.idepth);
  }
  const MeasureContext m{cur,
                         T_cur_kf.rotation().matrix().cast<float>(),
                         T_cur_kf.translation().cast<float>(),
                         static_cast<float>(std::exp(affine.a)),
                         static_cast<float>(affine.b),
                         config.max_search_rms * config.max_search_rms * kPatternSize,
                         20.0f * upper_median(std::move(depths), 1.0f),
                         config};
  // This frame's measurement of each point (information 0: none).
  std::vector<float> measured(kf.points.size(), 0.0f), measured_info(kf.points.size(), 0.0f);
  for (std::size_t i = 0; i < kf.points.size(); ++i) measure_point(m, kf.points[i], measured[i], measured_info[i]);
  DepthUpdate out;
  out.scale = anchor_scale(kf, measured, measured_info, config);
  // Fusion of the rescaled measurements (d → d/s, information · s²).
  const auto gauge = static_cast<float>(out.scale);
  for (std::size_t i = 0; i < kf.points.size(); ++i) {
    KeyframePoint& p = kf.points[i];
    if (measured_info[i] <= 0) {
      continue;
    }
    const float d = measured[i] / gauge, info_m = measured_info[i] * gauge * gauge;
    const float info = p.info + info_m;
    p.idepth = (p.info * p.idepth + info_m * d) / info;
    p.info = std::min(info, config.max_relative_info / (p.idepth * p.idepth));
    ++out.updated;
  }
  // Points that keep failing see something else now (occlusion, reflection): drop them.
  std::erase_if(kf.points, [](const KeyframePoint& p) { return p.failures > 4; });
  return out;
}

}  // namespace fednav::vision::detail
