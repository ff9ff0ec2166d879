// Region-adaptive gradient point selection (DSO §3.2).
#include <fednav/vision/point_selection.hpp>

#include <algorithm>
#include <cmath>

namespace fednav::vision {

namespace {

// Median gradient magnitude per region, from a 64-bin histogram, then smoothed over 3x3 regions.
std::vector<float> region_thresholds(const std::vector<float>& grad, int w, int h, int region, int& rw, int& rh) {
  rw = std::max(1, w / region);
  rh = std::max(1, h / region);
  std::vector<float> median(static_cast<std::size_t>(rw) * rh, 0.0f);
  for (int ry = 0; ry < rh; ++ry) {
    for (int rx = 0; rx < rw; ++rx) {
      int hist[64] = {};
      int count = 0;
      const int x1 = rx == rw - 1 ? w : (rx + 1) * region, y1 = ry == rh - 1 ? h : (ry + 1) * region;
      for (int y = ry * region; y < y1; ++y) {
        for (int x = rx * region; x < x1; ++x) {
          ++hist[std::min(63, static_cast<int>(grad[static_cast<std::size_t>(y) * w + x]))];
          ++count;
        }
      }
      int acc = 0, bin = 0;
      while (bin < 63 && acc + hist[bin] < count / 2) {
        acc += hist[bin++];
      }
      median[static_cast<std::size_t>(ry) * rw + rx] = static_cast<float>(bin) + 0.5f;
    }
  }
  std::vector<float> smoothed(median.size());
  for (int ry = 0; ry < rh; ++ry) {
    for (int rx = 0; rx < rw; ++rx) {
      float sum = 0;
      int n = 0;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = rx + dx, y = ry + dy;
          if (x >= 0 && y >= 0 && x < rw && y < rh) {
            sum += median[static_cast<std::size_t>(y) * rw + x];
            ++n;
          }
        }
      }
      smoothed[static_cast<std::size_t>(ry) * rw + rx] = sum / static_cast<float>(n);
    }
  }
  return smoothed;
}

/// Gradient magnitude and per-pixel threshold (its region's median plus the offset) of one level.
struct GradientField {
  int w = 0, h = 0;
  std::vector<float> grad, threshold;
};

GradientField gradient_field(const PyramidLevel& level, const PointSelectionConfig& config) {
  GradientField f;
  f.w = level.width;
  f.h = level.height;
  const int w = f.w, h = f.h;
  f.grad.resize(static_cast<std::size_t>(w) * h);
  for (std::size_t i = 0; i < f.grad.size(); ++i) {
    f.grad[i] = std::hypot(level.pixels[i][1], level.pixels[i][2]);
  }
  int rw = 0, rh = 0;
  const std::vector<float> median = region_thresholds(f.grad, w, h, config.region_size, rw, rh);
  f.threshold.resize(f.grad.size());
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int rx = std::min(rw - 1, x / config.region_size), ry = std::min(rh - 1, y / config.region_size);
      f.threshold[static_cast<std::size_t>(y) * w + x] =
          median[static_cast<std::size_t>(ry) * rw + rx] + config.threshold_offset;
    }
  }
  return f;
}

/// The strongest pixel of the box [x0, x1) x [y0, y1) whose gradient exceeds its threshold times
/// `factor`, or (-1, -1) when there is none.
Eigen::Vector2i strongest_in(const GradientField& f, int x0, int x1, int y0, int y1, float factor) {
  float best = 0;
  Eigen::Vector2i best_p(-1, -1);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * f.w + x;
      if (f.grad[i] > f.threshold[i] * factor && f.grad[i] > best) {
        best = f.grad[i];
        best_p = {x, y};
      }
    }
  }
  return best_p;
}

/// One pass at `cell` px: in each cell the strongest pixel above threshold; then, on each 2x2
/// group of cells that got none, the strongest above threshold · second_pass_factor.
std::vector<Eigen::Vector2i> select_pass(const GradientField& f, int cell, const PointSelectionConfig& config) {
  const int w = f.w, h = f.h, b = config.border;
  std::vector<Eigen::Vector2i> points;
  const int cw = (w - 2 * b + cell - 1) / cell, ch = (h - 2 * b + cell - 1) / cell;
  std::vector<char> has(static_cast<std::size_t>(cw) * ch, 0);
  for (int cy = 0; cy < ch; ++cy) {
    for (int cx = 0; cx < cw; ++cx) {
      const Eigen::Vector2i p = strongest_in(f, b + cx * cell, std::min(w - b, b + (cx + 1) * cell), b + cy * cell,
                                             std::min(h - b, b + (cy + 1) * cell), 1.0f);
      if (p.x() >= 0) {
        points.push_back(p);
        has[static_cast<std::size_t>(cy) * cw + cx] = 1;
      }
    }
  }
  for (int cy = 0; cy < ch; cy += 2) {
    for (int cx = 0; cx < cw; cx += 2) {
      bool empty = true;
      for (int dy = 0; dy < 2 && empty; ++dy) {
        for (int dx = 0; dx < 2 && empty; ++dx) {
          if (cx + dx < cw && cy + dy < ch && has[static_cast<std::size_t>(cy + dy) * cw + cx + dx]) {
            empty = false;
          }
        }
      }
      if (!empty) {
        continue;
      }
      const Eigen::Vector2i p = strongest_in(f, b + cx * cell, std::min(w - b, b + (cx + 2) * cell), b + cy * cell,
                                             std::min(h - b, b + (cy + 2) * cell), config.second_pass_factor);
      if (p.x() >= 0) {
        points.push_back(p);
      }
    }
  }
  return points;
}

}  // namespace

std::vector<Eigen::Vector2i> select_points(const PyramidLevel& level, const PointSelectionConfig& config) {
  const GradientField f = gradient_field(level, config);
  const int w = f.w, h = f.h, b = config.border;
  // Adapt the cell size to the wanted count (the count falls roughly with the cell area).
  const int target = std::max(1, config.target_points);
  double cell = std::sqrt(static_cast<double>(w - 2 * b) * (h - 2 * b) / target);
  std::vector<Eigen::Vector2i> points;
  for (int attempt = 0; attempt < 4; ++attempt) {
    const int c = std::max(1, static_cast<int>(std::lround(cell)));
    points = select_pass(f, c, config);
    const double ratio = static_cast<double>(points.size()) / target;
    if (points.empty() || (ratio > 0.8 && ratio < 1.25) || c == 1) {
      break;
    }
    cell = std::max(1.0, cell * std::sqrt(ratio));
  }
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2i& a, const Eigen::Vector2i& c) {
    return a.y() != c.y() ? a.y() < c.y() : a.x() < c.x();
  });
  return points;
}

}  // namespace fednav::vision
