#include <fednav/sim/pictures.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace fednav::sim {
namespace {

using Rgb = std::array<std::uint8_t, 3>;

void put(io::Image8& im, int x, int y, const Rgb& c) {
  if (x < 0 || y < 0 || x >= im.width || y >= im.height) return;
  const std::size_t i = (static_cast<std::size_t>(y) * im.width + x) * 3;
  im.pixels[i] = c[0], im.pixels[i + 1] = c[1], im.pixels[i + 2] = c[2];
}

void disc(io::Image8& im, double cx, double cy, double r, const Rgb& c) {
  for (int y = static_cast<int>(cy - r); y <= static_cast<int>(cy + r); ++y)
    for (int x = static_cast<int>(cx - r); x <= static_cast<int>(cx + r); ++x)
      if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r) put(im, x, y, c);
}

void line(io::Image8& im, Eigen::Vector2d a, Eigen::Vector2d b, double width, const Rgb& c) {
  const int steps = static_cast<int>(std::ceil((b - a).norm() * 2)) + 1;
  for (int k = 0; k <= steps; ++k) {
    const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / steps);
    disc(im, p.x(), p.y(), width / 2, c);
  }
}

Rgb ring_colour(int ring, int rings) {
  const double h = 5.0 * ring / std::max(rings - 1, 1);  // hue 0..300°
  const int i = static_cast<int>(h);
  const double f = h - i;
  const auto v = [](double x) { return static_cast<std::uint8_t>(std::clamp(x, 0.0, 1.0) * 255); };
  switch (i) {
    case 0:
      return {v(1), v(f), 0};
    case 1:
      return {v(1 - f), v(1), 0};
    case 2:
      return {0, v(1), v(f)};
    case 3:
      return {0, v(1 - f), v(1)};
    default:
      return {v(f), 0, v(1)};
  }
}

// Pixels of the floor map: x east from floor_min, y south from floor_max, `mpp` metres per pixel.
struct MapFrame {
  const World& world;
  double mpp;
  [[nodiscard]] Eigen::Vector2d to_pixel(const Eigen::Vector2d& p) const {
    return Eigen::Vector2d((p.x() - world.floor_min.x()) / mpp, (world.floor_max.y() - p.y()) / mpp);
  }
  [[nodiscard]] Eigen::Vector2d to_world(int x, int y) const {
    return Eigen::Vector2d(world.floor_min.x() + (x + 0.5) * mpp, world.floor_max.y() - (y + 0.5) * mpp);
  }
};

// Floor: light grey, with the 1 m / 5 m grid.
void draw_floor(io::Image8& im, const MapFrame& frame) {
  const double mpp = frame.mpp;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      const Eigen::Vector2d w = frame.to_world(x, y);
      const auto on = [&](double period) {
        return std::fmod(std::abs(w.x()) + mpp / 2, period) < mpp || std::fmod(std::abs(w.y()) + mpp / 2, period) < mpp;
      };
      put(im, x, y, on(5.0) ? Rgb{170, 190, 220} : on(1.0) ? Rgb{212, 220, 232} : Rgb{238, 238, 238});
    }
}

// Floor patches tinted, furniture brown-grey by height, walls and pillars that reach the ceiling black.
Rgb footprint_colour(const Footprint& f, double ceiling_height) {
  if (f.z_max < 0.02) return {222, 228, 212};
  if (f.z_max < ceiling_height - 0.01) {
    const auto g = static_cast<std::uint8_t>(std::clamp(200.0 - 40.0 * f.z_max, 60.0, 200.0));
    return {static_cast<std::uint8_t>(g * 0.85), static_cast<std::uint8_t>(g * 0.78),
            static_cast<std::uint8_t>(g * 0.66)};
  }
  return {30, 30, 30};
}

// The pixels inside the footprint's (counter-clockwise, convex) polygon.
void draw_footprint(io::Image8& im, const MapFrame& frame, const Footprint& f, const Rgb& colour) {
  Eigen::Vector2d lo = f.corners.front(), hi = lo;
  for (const auto& c : f.corners) lo = lo.cwiseMin(c), hi = hi.cwiseMax(c);
  const Eigen::Vector2d p0 = frame.to_pixel({lo.x(), hi.y()}), p1 = frame.to_pixel({hi.x(), lo.y()});
  for (int y = static_cast<int>(p0.y()); y <= static_cast<int>(p1.y()) + 1; ++y)
    for (int x = static_cast<int>(p0.x()); x <= static_cast<int>(p1.x()) + 1; ++x) {
      const Eigen::Vector2d w = frame.to_world(x, y);
      bool inside = true;
      for (std::size_t i = 0; i < f.corners.size() && inside; ++i) {
        const Eigen::Vector2d a = f.corners[i], b = f.corners[(i + 1) % f.corners.size()];
        inside = (b - a).x() * (w - a).y() - (b - a).y() * (w - a).x() >= 0.0;
      }
      if (inside) put(im, x, y, colour);
    }
}

// The path in red, its start a green disc, its end a blue square.
void draw_path(io::Image8& im, const MapFrame& frame, const std::vector<Eigen::Vector2d>& path) {
  for (std::size_t i = 1; i < path.size(); ++i)
    line(im, frame.to_pixel(path[i - 1]), frame.to_pixel(path[i]), 3.0, {220, 20, 20});
  if (path.empty()) return;
  const Eigen::Vector2d s = frame.to_pixel(path.front()), e = frame.to_pixel(path.back());
  disc(im, s.x(), s.y(), 9, {0, 160, 0});
  for (int dy = -6; dy <= 6; ++dy)
    for (int dx = -6; dx <= 6; ++dx) put(im, static_cast<int>(e.x()) + dx, static_cast<int>(e.y()) + dy, {20, 60, 220});
}

}  // namespace

io::Image8 render_map(const World& world, const std::vector<Eigen::Vector2d>& path, double mpp) {
  const Eigen::Vector2d extent = world.floor_max - world.floor_min;
  io::Image8 im;
  im.width = static_cast<int>(std::ceil(extent.x() / mpp));
  im.height = static_cast<int>(std::ceil(extent.y() / mpp));
  im.channels = 3;
  im.pixels.assign(static_cast<std::size_t>(im.width) * im.height * 3, 255);
  const MapFrame frame{world, mpp};
  draw_floor(im, frame);
  // Obstacles from their footprints, lowest first.
  std::vector<const Footprint*> order;
  for (const Footprint& f : world.footprints) order.push_back(&f);
  std::stable_sort(order.begin(), order.end(),
                   [](const Footprint* a, const Footprint* b) { return a->z_max < b->z_max; });
  for (const Footprint* f : order) draw_footprint(im, frame, *f, footprint_colour(*f, world.ceiling_height));
  draw_path(im, frame, path);
  return im;
}

io::Image8 render_scan_bev(const LidarScan& scan, double half_extent, int size) {
  io::Image8 im;
  im.width = im.height = size;
  im.channels = 3;
  im.pixels.assign(static_cast<std::size_t>(size) * size * 3, 0);
  const double ppm = size / (2.0 * half_extent);
  const double c = size / 2.0;
  for (double r = 5.0; r <= half_extent; r += 5.0) {
    for (int k = 0; k < 2000; ++k) {
      const double a = 2 * 3.141592653589793 * k / 2000;
      put(im, static_cast<int>(c + r * ppm * std::cos(a)), static_cast<int>(c - r * ppm * std::sin(a)), {60, 60, 60});
    }
  }
  int rings = 1;
  for (const LidarPoint& p : scan.points) rings = std::max(rings, p.ring + 1);
  for (const LidarPoint& p : scan.points) {
    const Rgb colour = ring_colour(p.ring, rings);
    const int x = static_cast<int>(c - p.y * ppm), y = static_cast<int>(c - p.x * ppm);  // forward up, left left
    put(im, x, y, colour);
    put(im, x + 1, y, colour);
    put(im, x, y + 1, colour);
    put(im, x + 1, y + 1, colour);
  }
  disc(im, c, c, 4, {255, 255, 255});
  line(im, {c, c}, {c, c - 16}, 3, {255, 255, 255});  // +x: forward
  line(im, {c, c}, {c - 10, c}, 1, {160, 160, 160});  // +y: azimuth 0 (eq. 1)
  return im;
}

}  // namespace fednav::sim
