#include <fednav/core/error.hpp>
#include <fednav/features/voxel_sift.hpp>

#include "features/sparse_voxels.hpp"
#include "features/surface_heading.hpp"
#include "features/voxel_descriptor.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace fednav::features {
namespace {

using detail::SparseVoxels;

void check(const VoxelSiftConfig& c) {
  const auto fail = [](const std::string& what) { throw Error("Voxel-SIFT configuration: " + what); };
  if (!(c.voxel_size > 0.0) || !std::isfinite(c.voxel_size)) fail("voxel_size must be positive");
  if (!(c.base_scale > 0.0) || !std::isfinite(c.base_scale)) fail("base_scale must be positive");
  if (c.levels < 4 || c.levels > 8) fail("levels must be in [4, 8], got " + std::to_string(c.levels));
  if (!(c.kernel_extent >= 2.0 && c.kernel_extent <= 4.0)) fail("kernel_extent must be in [2, 4]");
  if (!(c.levels * c.base_scale * c.kernel_extent <= 24.0))
    fail("levels x base_scale x kernel_extent must be ≤ 24 voxels");
  if (!(c.scale_exponent >= 0.0 && c.scale_exponent <= 4.0)) fail("scale_exponent must be in [0, 4]");
  if (!(c.contrast_threshold >= 0.0)) fail("contrast_threshold must be ≥ 0");
  if (!(c.edge_ratio >= 1.0)) fail("edge_ratio must be ≥ 1");
  if (!(c.max_offset > 0.0)) fail("max_offset must be positive");
  if (!(c.descriptor_cell >= 0.0)) fail("descriptor_cell must be ≥ 0");
  if (c.descriptor_bins < 2 || c.descriptor_bins > 32) fail("descriptor_bins must be in [2, 32]");
}

/// Squared distances are looked up in steps of 1/table_steps voxel².
constexpr int table_steps = 8;

/// The Gaussians of eq. 6, G_k(d) = (√(2π)σ_k)⁻³ exp(−‖d‖²/(2σ_k²)) with σ_k = k δ (voxels), cut at
/// kernel_extent·σ_k, tabulated over ‖d‖² (the 3D Gaussian is the product of three 1D ones, so
/// a single lookup per pair serves all levels). table[i * stride + k] for ‖d‖² ≈ i / table_steps;
/// rows padded to `stride` floats so that a row is added with two 4-wide vector operations.
constexpr int stride = 8;

struct GaussianTable {
  int levels = 0;
  double radius = 0.0;  ///< largest cut, voxels
  std::vector<float> table;
  [[nodiscard]] std::size_t entries() const { return table.size() / stride; }
};

GaussianTable make_table(const VoxelSiftConfig& c) {
  GaussianTable g;
  g.levels = c.levels;
  g.radius = c.kernel_extent * c.levels * c.base_scale;
  const auto n = static_cast<std::size_t>(std::ceil(g.radius * g.radius * table_steps)) + 1;
  g.table.assign(n * stride, 0.f);
  for (int k = 0; k < c.levels; ++k) {
    const double sigma = (k + 1) * c.base_scale;
    const double cut2 = std::pow(c.kernel_extent * sigma, 2);
    const double norm = std::pow(std::sqrt(2.0 * std::numbers::pi) * sigma, -3.0);
    for (std::size_t i = 0; i < n; ++i) {
      const double r2 = static_cast<double>(i) / table_steps;
      if (r2 <= cut2)
        g.table[i * stride + static_cast<std::size_t>(k)] =
            static_cast<float>(norm * std::exp(-0.5 * r2 / (sigma * sigma)));
    }
  }
  return g;
}

/// Occupied voxels with their point centroids, in voxel units relative to the grid origin: the
/// samples of M. Using the centroid (not the voxel centre) keeps M nearly invariant to how the
/// grid happens to cut the surfaces, which is what makes keypoints repeat under rotation.
std::vector<Eigen::Vector3f> centroids(const cloud::PointCloud& cloud, const SparseVoxels& g) {
  std::vector<Eigen::Vector3f> c(g.size());
  for (std::size_t v = 0; v < g.size(); ++v) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::uint32_t k = g.point_begin[v]; k < g.point_begin[v + 1]; ++k) sum += cloud.points[g.point_index[k]];
    const double n = static_cast<double>(g.point_begin[v + 1] - g.point_begin[v]);
    c[v] = ((sum / n - g.origin) / g.voxel_size).cast<float>();
  }
  return c;
}

/// Mass of each occupied voxel: its points, each weighing 1/ρ, the local point density, so that M
/// measures surface (or line) extent, not sampling density nor how the grid cuts the surfaces:
/// m_v = 2π n_v / ρ_v, ρ_v = Σ_u n_u exp(−‖c_u − c_v‖² / 2) over the 3x3x3 voxels u (centroids c
/// in voxel units; 2π = ∫ exp(−‖d‖²/2) over a plane, so that a voxel of a densely sampled plane
/// holds about one unit, as with occupancy). A voxel's mass moves smoothly with its points — one point crossing a voxel
/// face moves 1/ρ of mass, where binary occupancy would switch a whole unit on or off — and, since a plane tilted to
/// the grid shares its points among more voxels (|n|₁ per unit area), ρ stays and the mass per unit area is the same
/// for every orientation.
std::vector<float> density_mass(const SparseVoxels& g, const std::vector<Eigen::Vector3f>& c,
                                const std::vector<std::int32_t>& neighbours) {
  std::vector<float> mass(g.size(), 1.f);
  for (std::size_t v = 0; v < g.size(); ++v) {
    const std::int32_t* nbr = &neighbours[27 * v];
    float rho = 0.f;
    for (int q = 0; q < 27; ++q) {
      const std::int32_t u = nbr[q];
      if (u < 0) continue;
      const auto uu = static_cast<std::size_t>(u);
      const float n = static_cast<float>(g.point_begin[uu + 1] - g.point_begin[uu]);
      rho += n * std::exp(-0.5f * (c[uu] - c[v]).squaredNorm());
    }
    mass[v] = 2.f * std::numbers::pi_v<float> * static_cast<float>(g.point_begin[v + 1] - g.point_begin[v]) / rho;
  }
  return mass;
}

/// Mass of each occupied voxel: its point count over the mean count per occupied voxel. The
/// Gaussian sum over voxel centroids weighted by counts is then (to second order in the spread of
/// a voxel's points) the sum over the points themselves, which does not depend on how the grid
/// cuts the cloud: turning the cloud moves the samples, not the function. Occupancy (one unit per
/// voxel) does depend on it: a wall turned 30° to the grid occupies 1.37x as many voxels per metre.
/// Dividing by the mean keeps the contrast threshold in occupancy-like units for any density.
std::vector<float> point_mass(const SparseVoxels& g) {
  std::vector<float> mass(g.size());
  const float mean = static_cast<float>(g.point_index.size()) / static_cast<float>(g.size());
  for (std::size_t v = 0; v < g.size(); ++v)
    mass[v] = static_cast<float>(g.point_begin[v + 1] - g.point_begin[v]) / mean;
  return mass;
}

#if defined(__SSE2__)
/// For each 4-bit mask, the lanes whose bit is set, in order (the rest padding): storing
/// compact_lanes[mask] + i appends the selected indices among i..i+3.
struct alignas(16) Lanes {
  std::array<std::int32_t, 4> lane{};
  int count = 0;  ///< bits set (std::popcount is a library call without -mpopcnt)
  [[nodiscard]] const std::int32_t* data() const { return lane.data(); }
};
constexpr std::array<Lanes, 16> make_compact_lanes() {
  std::array<Lanes, 16> t{};
  for (int mask = 0; mask < 16; ++mask) {
    int n = 0;
    for (int l = 0; l < 4; ++l) {
      if (mask & (1 << l)) t[static_cast<std::size_t>(mask)].lane[static_cast<std::size_t>(n++)] = l;
    }
    t[static_cast<std::size_t>(mask)].count = n;
  }
  return t;
}
constexpr std::array<Lanes, 16> compact_lanes = make_compact_lanes();
#endif

/// The occupied voxels around one block as kernel sources: centroids and masses in structure of
/// arrays, sorted into shells of one voxel's width by their distance to the block's centre
/// (shell_end[s]: the sources in shells below s).
struct BlockSources {
  std::vector<std::uint32_t> box, shell, shell_end, fill;
  std::vector<float> sx, sy, sz, sw;
};

void gather_block_sources(const SparseVoxels& g, const std::vector<Eigen::Vector3f>& c, const std::vector<float>& mass,
                          std::size_t b, int reach, int shells, const Eigen::Vector3f& centre, BlockSources& s) {
  const Eigen::Vector3i lo = g.block_coords[b] * detail::block_size - Eigen::Vector3i::Constant(reach);
  const Eigen::Vector3i hi = lo + Eigen::Vector3i::Constant(detail::block_size - 1 + 2 * reach);
  s.box.clear();
  g.for_each_in_box(lo, hi, [&](std::uint32_t v) { s.box.push_back(v); });
  const std::size_t n = s.box.size();
  // Counting sort of the sources by shell.
  s.shell_end.assign(static_cast<std::size_t>(shells) + 1, 0u);
  s.shell.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.shell[i] = static_cast<std::uint32_t>(std::min((c[s.box[i]] - centre).norm(), static_cast<float>(shells - 1)));
    ++s.shell_end[s.shell[i] + 1];
  }
  for (std::size_t k = 1; k < s.shell_end.size(); ++k) s.shell_end[k] += s.shell_end[k - 1];
  s.fill.assign(s.shell_end.begin(), s.shell_end.end() - 1);
  s.sx.resize(n);
  s.sy.resize(n);
  s.sz.resize(n);
  s.sw.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t j = s.fill[s.shell[i]]++;
    const std::uint32_t u = s.box[i];
    s.sx[j] = c[u].x();
    s.sy[j] = c[u].y();
    s.sz[j] = c[u].z();
    s.sw[j] = mass[u];
  }
}

/// Squared distances r2[i] from a = (ax, ay, az) to the first `reachable` sources, and the
/// indices of those within max_r2 compacted into `inside_index` (branch-free, fused); returns
/// their count. Four at a time where SSE2 is there (the scalar compaction's one store and carried
/// add per source costs a third of the scale space's time). The scalar loop's arithmetic, in its
/// order: same results. `inside_index` holds 3 entries more than `reachable`.
std::size_t sources_within(const BlockSources& s, std::size_t reachable, float ax, float ay, float az, float max_r2,
                           std::vector<float>& r2, std::vector<std::uint32_t>& inside_index) {
  std::size_t inside = 0;
  std::size_t i = 0;
#if defined(__SSE2__)
  const __m128 vx = _mm_set1_ps(ax), vy = _mm_set1_ps(ay), vz = _mm_set1_ps(az), vmax = _mm_set1_ps(max_r2);
  for (; i + 4 <= reachable; i += 4) {
    const __m128 dx = _mm_sub_ps(_mm_loadu_ps(&s.sx[i]), vx);
    const __m128 dy = _mm_sub_ps(_mm_loadu_ps(&s.sy[i]), vy);
    const __m128 dz = _mm_sub_ps(_mm_loadu_ps(&s.sz[i]), vz);
    const __m128 d2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)), _mm_mul_ps(dz, dz));
    _mm_storeu_ps(&r2[i], d2);
    const int mask = _mm_movemask_ps(_mm_cmple_ps(d2, vmax));
    const __m128i picked = _mm_add_epi32(_mm_load_si128(reinterpret_cast<const __m128i*>(compact_lanes[mask].data())),
                                         _mm_set1_epi32(static_cast<int>(i)));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(&inside_index[inside]), picked);
    inside += static_cast<std::size_t>(compact_lanes[mask].count);
  }
#endif
  for (; i < reachable; ++i) {
    const float dx = s.sx[i] - ax, dy = s.sy[i] - ay, dz = s.sz[i] - az;
    r2[i] = dx * dx + dy * dy + dz * dz;
    inside_index[inside] = static_cast<std::uint32_t>(i);
    inside += r2[i] <= max_r2 ? 1 : 0;
  }
  return inside;
}

/// Eq. 5: M_k = M ⊗ G_k at every occupied voxel (M: the voxel masses above, each at its voxel's
/// centroid). Blockwise: each 8x8x8 block gathers the occupied voxels within the kernel radius once
/// (structure of arrays, so the distance pass vectorises), sorted into shells by their distance to
/// the block's centre; a voxel at distance d from the centre visits only the shells up to radius + d
/// (about half the box), and keeps the indices of the sources within the radius (one store per
/// source: that compaction, not the arithmetic, is what costs). Row-major [voxel][level].
std::vector<float> scale_space(const SparseVoxels& g, const std::vector<Eigen::Vector3f>& c,
                               const std::vector<float>& mass, const GaussianTable& t) {
  const int K = t.levels;
  // Centroids lie inside their voxels, so sources within the radius differ in voxel coordinates
  // by at most floor(radius) + 1.
  const auto reach = static_cast<int>(std::floor(t.radius)) + 1;
  const float max_r2 = static_cast<float>(t.entries() - 1) / table_steps;
  const float radius = std::sqrt(max_r2);
  // Shells of one voxel's width around the block centre, out to the box's corners.
  const int shells = static_cast<int>(std::ceil(std::sqrt(3.0) * (0.5 * detail::block_size + reach))) + 1;
  std::vector<float> m(g.size() * static_cast<std::size_t>(K), 0.f);
  BlockSources sources;
  std::vector<std::uint32_t> inside_index;
  std::vector<float> r2;
  for (std::size_t b = 0; b < g.block_coords.size(); ++b) {
    const Eigen::Vector3f centre =
        (g.block_coords[b] * detail::block_size).cast<float>() + Eigen::Vector3f::Constant(0.5f * detail::block_size);
    gather_block_sources(g, c, mass, b, reach, shells, centre, sources);
    const std::size_t n = sources.box.size();
    r2.resize(n);
    inside_index.resize(n + 4);  // the 4-wide compaction stores up to 3 lanes past the count
    for (std::uint32_t k = g.block_begin[b]; k < g.block_begin[b + 1]; ++k) {
      const std::uint32_t v = g.block_voxels[k];
      // Sources in shells beyond radius + |voxel − centre| cannot lie within the radius.
      const auto last_shell = std::min(static_cast<int>(radius + (c[v] - centre).norm()) + 1, shells);
      const std::size_t reachable = sources.shell_end[static_cast<std::size_t>(last_shell)];
      const std::size_t inside =
          sources_within(sources, reachable, c[v].x(), c[v].y(), c[v].z(), max_r2, r2, inside_index);
      float row[stride] = {};  // fixed size: the compiler keeps it in registers
      for (std::size_t q = 0; q < inside; ++q) {
        const std::uint32_t i = inside_index[q];
        const float* w = &t.table[static_cast<std::size_t>(r2[i] * table_steps + 0.5f) * stride];
        const float a = sources.sw[i];
        for (int l = 0; l < stride; ++l) row[l] += a * w[l];
      }
      std::copy(row, row + K, m.begin() + static_cast<std::ptrdiff_t>(v * static_cast<std::size_t>(K)));
    }
  }
  return m;
}

struct Candidate {
  std::uint32_t voxel = 0;
  Eigen::Vector3d position;  ///< refined, voxel units relative to the grid origin
  double response = 0.0;
};

/// Quadratic fit D(x) ≈ d0 + gᵀx + ½ xᵀHx (least squares, minimum norm) over the extremum and its
/// occupied neighbours, x relative to the extremum's centroid. On a surface the data do not
/// constrain the normal direction: the minimum-norm solution leaves it flat, so the tests below
/// act in the directions the samples span, as SIFT's 2D tests act on an image.
struct QuadraticFit {
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
  bool ok = false;
};

QuadraticFit fit_quadratic(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& d) {
  QuadraticFit f;
  const auto n = static_cast<Eigen::Index>(x.size());
  if (n < 10) return f;
  Eigen::MatrixXd A(n, 10);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d& p = x[static_cast<std::size_t>(i)];
    A.row(i) << 1.0, p.x(), p.y(), p.z(), 0.5 * p.x() * p.x(), 0.5 * p.y() * p.y(), 0.5 * p.z() * p.z(), p.x() * p.y(),
        p.x() * p.z(), p.y() * p.z();
    b[i] = d[static_cast<std::size_t>(i)];
  }
  const Eigen::VectorXd s = A.completeOrthogonalDecomposition().solve(b);
  if (!s.allFinite()) return f;
  f.gradient = s.segment<3>(1);
  f.hessian << s[4], s[7], s[8], s[7], s[5], s[9], s[8], s[9], s[6];
  f.ok = true;
  return f;
}

/// The scale-normalised difference of Gaussians of eq. 7 over the scale space `m` (K values per
/// voxel): DoG_j = (M_{j+1} − M_j) (σ_mid/δ)^p. p = 1 gives Lindeberg's σ²∇²; p = 2 also undoes the
/// 1/σ fall-off of a blurred surface (LiDAR points sample surfaces).
class DogSpace {
 public:
  DogSpace(const std::vector<float>& m, const VoxelSiftConfig& config)
      : m_(m), K_(config.levels), norm_(static_cast<std::size_t>(config.levels - 1)) {
    for (int j = 0; j + 1 < K_; ++j)
      norm_[static_cast<std::size_t>(j)] = static_cast<float>(std::pow(j + 1.5, config.scale_exponent));
  }
  [[nodiscard]] float operator()(std::size_t v, int j) const {
    const float* row = &m_[v * static_cast<std::size_t>(K_)];
    return (row[j + 1] - row[j]) * norm_[static_cast<std::size_t>(j)];
  }
  [[nodiscard]] int levels() const { return K_; }

 private:
  const std::vector<float>& m_;
  int K_;
  std::vector<float> norm_;
};

/// Whether DoG value d of voxel v at scale j is a strict extremum over the 3x3x3 voxels `nbr` of
/// its own and both adjacent scales (the occupied ones: the scale space is sampled on the surface,
/// where keypoints must lie).
bool is_extremum(const DogSpace& dog, const std::int32_t* nbr, std::size_t v, int j, float d) {
  for (int q = 0; q < 27; ++q) {
    if (nbr[q] < 0) continue;
    const auto u = static_cast<std::size_t>(nbr[q]);
    for (int l = j - 1; l <= j + 1; ++l) {
      if (u == v && l == j) continue;
      const float o = dog(u, l);
      if (d > 0 ? o >= d : o <= d) return false;
    }
  }
  return true;
}

/// Sub-voxel refinement and edge test of the extremum d of voxel v at scale j, from a quadratic fit
/// over its neighbourhood; no value when the edge or offset test rejects it. `fit_x`, `fit_d` are
/// scratch.
std::optional<Candidate> refine_extremum(const DogSpace& dog, const std::vector<Eigen::Vector3f>& c,
                                         const std::int32_t* nbr, std::size_t v, int j, float d,
                                         const VoxelSiftConfig& config, std::vector<Eigen::Vector3d>& fit_x,
                                         std::vector<double>& fit_d) {
  fit_x.clear();
  fit_d.clear();
  for (int q = 0; q < 27; ++q) {
    if (nbr[q] < 0) continue;
    const auto u = static_cast<std::size_t>(nbr[q]);
    fit_x.push_back((c[u] - c[v]).cast<double>());
    fit_d.push_back(dog(u, j));
  }
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  double response = std::fabs(d);
  const QuadraticFit f = fit_quadratic(fit_x, fit_d);
  if (f.ok) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(f.hessian);
    // Curvatures signed so that an extremum has positive ones; the two strongest must both be
    // positive and of similar size (SIFT's edge test), the third may be flat (a surface).
    Eigen::Vector3d e = d > 0 ? Eigen::Vector3d(-es.eigenvalues()) : Eigen::Vector3d(es.eigenvalues());
    std::sort(e.data(), e.data() + 3, [](double a, double b) { return std::fabs(a) > std::fabs(b); });
    if (!(e[0] > 0.0 && e[1] > 0.0) || e[0] > config.edge_ratio * e[1]) return std::nullopt;
    // Newton step in the well-curved directions only (the flat one is undetermined).
    const Eigen::Matrix3d V = es.eigenvectors();
    for (int a = 0; a < 3; ++a) {
      const double lambda = es.eigenvalues()[a];
      if (std::fabs(lambda) > 1e-3 * std::fabs(e[0])) offset -= V.col(a) * (V.col(a).dot(f.gradient) / lambda);
    }
    if (!offset.allFinite() || offset.cwiseAbs().maxCoeff() > config.max_offset) return std::nullopt;
    response = std::fabs(d + 0.5 * f.gradient.dot(offset));
    if (response < config.contrast_threshold) return std::nullopt;
  }
  return Candidate{static_cast<std::uint32_t>(v), c[v].cast<double>() + offset, response};
}

/// The refined DoG extrema of every voxel and inner scale, in voxel order.
std::vector<Candidate> find_extrema(const DogSpace& dog, const std::vector<Eigen::Vector3f>& c,
                                    const std::vector<std::int32_t>& neighbours, const VoxelSiftConfig& config) {
  const int K = dog.levels();
  std::vector<Candidate> found;
  std::vector<Eigen::Vector3d> fit_x;
  std::vector<double> fit_d;
  for (std::size_t v = 0; v < c.size(); ++v) {
    for (int j = 1; j + 1 < K - 1; ++j) {
      const float d = dog(v, j);
      if (std::fabs(d) < config.contrast_threshold) continue;
      // Its own adjacent scales first: no neighbour lookup needed, and most voxels fail here.
      const float below = dog(v, j - 1), above = dog(v, j + 1);
      if (d > 0 ? (below >= d || above >= d) : (below <= d || above <= d)) continue;
      const std::int32_t* nbr = &neighbours[27 * v];
      if (!is_extremum(dog, nbr, v, j, d)) continue;
      if (auto e = refine_extremum(dog, c, nbr, v, j, d, config, fit_x, fit_d)) found.push_back(*e);
    }
  }
  return found;
}

/// One candidate per voxel (its strongest scale), in voxel order.
void keep_strongest_per_voxel(std::vector<Candidate>& found) {
  std::sort(found.begin(), found.end(), [](const Candidate& a, const Candidate& b) {
    return a.voxel != b.voxel ? a.voxel < b.voxel : a.response > b.response;
  });
  found.erase(std::unique(found.begin(), found.end(),
                          [](const Candidate& a, const Candidate& b) { return a.voxel == b.voxel; }),
              found.end());
}

/// Back to the cloud: for each candidate the input point nearest the refined extremum, within its
/// 3x3x3 voxels (a point taken twice is kept once).
void snap_to_cloud(const cloud::PointCloud& cloud, const SparseVoxels& g, const std::vector<Candidate>& found,
                   Keypoints& out) {
  for (const Candidate& e : found) {
    const Eigen::Vector3d target = g.origin + e.position * g.voxel_size;
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_index = 0;
    const Eigen::Vector3i cv = g.coords[e.voxel];
    g.for_each_in_box(cv - Eigen::Vector3i::Ones(), cv + Eigen::Vector3i::Ones(), [&](std::uint32_t v) {
      for (std::uint32_t k = g.point_begin[v]; k < g.point_begin[v + 1]; ++k) {
        const double d2 = (cloud.points[g.point_index[k]] - target).squaredNorm();
        if (d2 < best) {
          best = d2;
          best_index = g.point_index[k];
        }
      }
    });
    if (std::find(out.source_index.begin(), out.source_index.end(), best_index) != out.source_index.end()) continue;
    out.points.push_back(cloud.points[best_index]);
    out.source_index.push_back(best_index);
    out.response.push_back(static_cast<float>(e.response));
  }
}

/// Keypoints of a cloud already in the grid's frame.
Keypoints detect_in_grid_frame(const cloud::PointCloud& cloud, const VoxelSiftConfig& config) {
  Keypoints out;
  if (config.describe) out.descriptors.resize(0, voxel_sift_descriptor_size(config));
  const SparseVoxels g = detail::build_sparse_voxels(cloud, config.voxel_size, config.max_voxels);
  if (g.size() == 0) return out;
  const GaussianTable table = make_table(config);
  const std::vector<Eigen::Vector3f> c = centroids(cloud, g);
  const std::vector<std::int32_t> neighbours = detail::neighbours27(g);
  const std::vector<float> mass = config.mass == VoxelMass::density  ? density_mass(g, c, neighbours)
                                  : config.mass == VoxelMass::points ? point_mass(g)
                                                                     : std::vector<float>(g.size(), 1.f);
  const std::vector<float> m = scale_space(g, c, mass, table);
  std::vector<Candidate> found = find_extrema(DogSpace(m, config), c, neighbours, config);
  keep_strongest_per_voxel(found);
  snap_to_cloud(cloud, g, found, out);
  if (config.describe) out.descriptors = detail::describe_keypoints(cloud, g, out.points, config, &neighbours);
  return out;
}

/// The frame the grid is laid in (VoxelSiftConfig::align_grid): the cloud turned by minus its
/// dominant surface heading, so that the scene's walls run along the grid's axes whatever the
/// sensor's heading. Without it the keypoints depend on the heading: on the simulated corridor
/// the chance-corrected repeatability is 0.87 with the cloud moved but not turned, 0.60 turned
/// 30° and 0.32 turned 45° (bench_keypoints --turn with align_grid off).
struct GridFrame {
  Eigen::Matrix3d R_grid_cloud = Eigen::Matrix3d::Identity();
  cloud::PointCloud points;  ///< positions only, in the grid's frame
  VoxelSiftConfig config;    ///< with the viewpoint in the grid's frame
};

GridFrame grid_frame(const cloud::PointCloud& cloud, const VoxelSiftConfig& config) {
  GridFrame f;
  f.config = config;
  const double heading = detail::dominant_surface_heading(cloud, 2.0 * config.voxel_size);
  f.R_grid_cloud = Eigen::AngleAxisd(-heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  f.points.points.reserve(cloud.size());
  for (const auto& p : cloud.points) f.points.points.push_back(f.R_grid_cloud * p);
  f.config.viewpoint = f.R_grid_cloud * config.viewpoint;
  return f;
}

/// Descriptors at `positions` of a cloud already in the grid's frame.
Descriptors describe_in_grid_frame(const cloud::PointCloud& cloud, const std::vector<Eigen::Vector3d>& positions,
                                   const VoxelSiftConfig& config) {
  const double cell = config.descriptor_cell > 0.0 ? config.descriptor_cell : config.voxel_size;
  const SparseVoxels g = detail::build_sparse_voxels(cloud, cell, config.max_voxels);
  return detail::describe_keypoints(cloud, g, positions, config);
}

}  // namespace

int voxel_sift_descriptor_size(const VoxelSiftConfig& config) { return 8 * 3 * config.descriptor_bins; }

Descriptors describe_voxel_sift(const cloud::PointCloud& cloud, const std::vector<Eigen::Vector3d>& positions,
                                const VoxelSiftConfig& config) {
  check(config);
  if (!config.align_grid) return describe_in_grid_frame(cloud, positions, config);
  const GridFrame f = grid_frame(cloud, config);
  std::vector<Eigen::Vector3d> turned;
  turned.reserve(positions.size());
  for (const auto& p : positions) turned.push_back(f.R_grid_cloud * p);
  return describe_in_grid_frame(f.points, turned, f.config);
}

Keypoints detect_voxel_sift(const cloud::PointCloud& cloud, const VoxelSiftConfig& config) {
  check(config);
  if (!config.align_grid) return detect_in_grid_frame(cloud, config);
  const GridFrame f = grid_frame(cloud, config);
  Keypoints out = detect_in_grid_frame(f.points, f.config);
  for (std::size_t i = 0; i < out.size(); ++i) out.points[i] = cloud.points[out.source_index[i]];
  return out;
}

}  // namespace fednav::features
