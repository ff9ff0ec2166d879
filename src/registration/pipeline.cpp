#include <fednav/registration/pipeline.hpp>

#include <fednav/cloud/voxel_grid.hpp>
#include <fednav/core/error.hpp>

#include <algorithm>
#include <chrono>
#include <numeric>
#include <random>
#include <string>

namespace fednav::registration {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// The fine-ICP settings for a method (the ICP methods override the error metric).
IcpConfig fine_config(const PipelineConfig& config) {
  IcpConfig c = config.fine_icp;
  if (config.method == Method::icp) c.method = IcpMethod::point_to_point;
  if (config.method == Method::icp_plane) c.method = IcpMethod::point_to_plane;
  return c;
}

bool needs_normals(const PipelineConfig& config) {
  // Normals also feed the degeneracy measure, so every method computes them.
  return config.normal_neighbors > 0;
}

// At most `max_points` points of the cloud (0 → all): a fixed pseudo-random choice, so the
// density stays even and the same input gives the same result; the storage order is kept.
std::vector<Eigen::Vector3d> thinned(const std::vector<Eigen::Vector3d>& points, std::size_t max_points) {
  if (max_points == 0 || points.size() <= max_points) return points;
  std::vector<std::size_t> index(points.size());
  std::iota(index.begin(), index.end(), std::size_t{0});
  std::mt19937_64 rng(7);
  for (std::size_t i = 0; i < max_points; ++i) {
    std::swap(index[i], index[i + static_cast<std::size_t>(rng() % (points.size() - i))]);
  }
  index.resize(max_points);
  std::sort(index.begin(), index.end());
  std::vector<Eigen::Vector3d> out;
  out.reserve(max_points);
  for (std::size_t i : index) out.push_back(points[i]);
  return out;
}

// Descriptors at the centroids of a `spacing` grid over the cloud instead of at DoG extrema; rows
// of empty regions (zero descriptors, which would all match each other) are left out.
features::Keypoints dense_keypoints(const cloud::PointCloud& cloud, double spacing,
                                    const features::VoxelSiftConfig& describe) {
  const std::vector<Eigen::Vector3d> centres = cloud::voxel_downsample(cloud, spacing).points;
  const features::Descriptors all = features::describe_voxel_sift(cloud, centres, describe);
  features::Keypoints kp;
  kp.descriptors.resize(all.rows(), all.cols());
  Eigen::Index rows = 0;
  for (Eigen::Index i = 0; i < all.rows(); ++i) {
    if (all.row(i).squaredNorm() == 0.0f) continue;
    kp.points.push_back(centres[static_cast<std::size_t>(i)]);
    kp.source_index.push_back(static_cast<std::size_t>(i));
    kp.descriptors.row(rows++) = all.row(i);
  }
  kp.descriptors.conservativeResize(rows, all.cols());
  return kp;
}

// `keypoints` (cloud → Keypoints with descriptors) on both clouds, then the stages of
// register_keypoints; the stage times add to `timings`.
template <typename MakeKeypoints>
RegistrationResult register_on(const MakeKeypoints& keypoints, const cloud::PointCloud& source,
                               const cloud::PointCloud& target, const std::vector<Eigen::Vector3d>& fine_source,
                               const IcpTarget& prepared, const PipelineConfig& config, StageTimings& timings) {
  const auto stage = Clock::now();
  const features::Keypoints source_kp = keypoints(source);
  const features::Keypoints target_kp = keypoints(target);
  timings.features += seconds_since(stage);
  RegistrationResult result = register_keypoints(source_kp, target_kp, fine_source, prepared, config);
  timings.matching += result.timings.matching;
  timings.ransac += result.timings.ransac;
  timings.keypoint_icp += result.timings.keypoint_icp;
  timings.fine_icp += result.timings.fine_icp;
  return result;
}

features::VoxelSiftConfig scaled(features::VoxelSiftConfig config, double scale) {
  config.voxel_size *= scale;
  config.descriptor_cell *= scale;  // 0 (= the voxel) stays 0
  return config;
}

// Fig. 2 from the keypoints on, then the fallbacks of PipelineConfig (coarse keypoints, dense
// descriptors) while the result is a failure that another set of correspondences could mend.
RegistrationResult register_globally(const cloud::PointCloud& source, const cloud::PointCloud& target,
                                     const std::vector<Eigen::Vector3d>& fine_source, const IcpTarget& prepared,
                                     const PipelineConfig& config, StageTimings& timings) {
  RegistrationResult result =
      register_on([&](const cloud::PointCloud& c) { return features::detect_voxel_sift(c, config.keypoints); }, source,
                  target, fine_source, prepared, config, timings);
  const auto retry = [&](const char* what, const auto& keypoints) {
    if (result.converged || result.failure == Failure::degenerate) return;
    RegistrationResult again = register_on(keypoints, source, target, fine_source, prepared, config, timings);
    if (again.converged) {
      result = std::move(again);
    } else {
      result.failure_reason += std::string("; ") + what + ": " + again.failure_reason;
    }
  };
  if (config.coarse_retry_scale > 0.0) {
    const features::VoxelSiftConfig coarse = scaled(config.keypoints, config.coarse_retry_scale);
    retry("on coarse keypoints", [&](const cloud::PointCloud& c) { return features::detect_voxel_sift(c, coarse); });
  }
  if (config.dense_retry_spacing > 0.0) {
    retry("on dense descriptors", [&](const cloud::PointCloud& c) { return dense_retry_keypoints(c, config); });
  }
  return result;
}

}  // namespace

features::Keypoints dense_retry_keypoints(const cloud::PointCloud& cloud, const PipelineConfig& config) {
  return dense_keypoints(cloud, config.dense_retry_spacing, scaled(config.keypoints, config.dense_retry_cell_scale));
}

const char* to_string(Method method) {
  switch (method) {
    case Method::voxel_sift:
      return "voxel-sift";
    case Method::icp:
      return "icp";
    case Method::icp_plane:
      return "icp-plane";
  }
  return "unknown";
}

Method parse_method(const std::string& name) {
  for (Method m : {Method::voxel_sift, Method::icp, Method::icp_plane}) {
    if (name == to_string(m)) return m;
  }
  throw Error("unknown registration method '" + name + "' (expected voxel-sift, icp or icp-plane)");
}

IcpConfig default_keypoint_icp_config() {
  IcpConfig c;
  c.method = IcpMethod::point_to_point;
  c.max_iterations = 20;
  c.max_correspondence_distance = 0.5;
  c.final_correspondence_distance = 0.0;
  c.min_correspondences = 6;
  c.min_fitness = 0.0;
  c.min_close_fitness = 0.0;
  c.fail_on_degenerate = false;
  return c;
}

IcpConfig default_fine_icp_config() {
  IcpConfig c;
  c.method = IcpMethod::point_to_plane;
  c.max_iterations = 50;
  c.max_correspondence_distance = 1.0;
  c.final_correspondence_distance = 0.3;
  c.min_fitness = 0.2;
  return c;
}

namespace {

void check_keypoint_config(const PipelineConfig& config) {
  if (config.min_keypoints < 3) throw Error("register_keypoints: min_keypoints must be >= 3");
  if (config.small_consensus_min_inliers != 0 && config.small_consensus_min_inliers < 3) {
    throw Error("register_keypoints: small_consensus_min_inliers must be 0 or >= 3");
  }
  if (!(config.small_consensus_min_close_fitness >= 0.0 && config.small_consensus_min_close_fitness <= 1.0)) {
    throw Error("register_keypoints: small_consensus_min_close_fitness must be in [0, 1]");
  }
}

// Fig. 2: descriptor matching, then RANSAC, which rejects wrong matches and gives the initial
// transform; with the fallback matching when the first consensus fails.
RegistrationResult match_and_ransac(const features::Keypoints& source_keypoints,
                                    const features::Keypoints& target_keypoints, const PipelineConfig& config,
                                    StageTimings& timings) {
  auto start = Clock::now();
  const std::vector<Correspondence> matches =
      match_descriptors(source_keypoints.descriptors, target_keypoints.descriptors, config.matching);
  timings.matching = seconds_since(start);
  start = Clock::now();
  RegistrationResult ransac = ransac_rigid(source_keypoints.points, target_keypoints.points, matches, config.ransac);
  timings.ransac = seconds_since(start);
  if (!ransac.converged && config.fallback_matching) {
    // Few keypoints (a room seen at 170°: 7 mutual matches, 4 right): the looser matching keeps
    // more right matches; RANSAC and the fine ICP's checks still reject a wrong consensus.
    start = Clock::now();
    const std::vector<Correspondence> more =
        match_descriptors(source_keypoints.descriptors, target_keypoints.descriptors, *config.fallback_matching);
    timings.matching += seconds_since(start);
    if (more.size() > matches.size()) {
      start = Clock::now();
      RegistrationResult retry = ransac_rigid(source_keypoints.points, target_keypoints.points, more, config.ransac);
      timings.ransac += seconds_since(start);
      if (retry.converged || retry.num_inliers > ransac.num_inliers) ransac = std::move(retry);
    }
  }
  return ransac;
}

// Fig. 2: ICP on the keypoint clouds refines T (kept only if it succeeds).
SE3 refine_on_keypoints(const features::Keypoints& source_keypoints, const features::Keypoints& target_keypoints,
                        const SE3& T, const PipelineConfig& config, StageTimings& timings) {
  const auto start = Clock::now();
  const IcpTarget keypoint_target(target_keypoints.points);
  const RegistrationResult refined = icp(source_keypoints.points, keypoint_target, T, config.keypoint_icp);
  timings.keypoint_icp = seconds_since(start);
  return refined.converged ? refined.T_target_source : T;
}

}  // namespace

RegistrationResult register_keypoints(const features::Keypoints& source_keypoints,
                                      const features::Keypoints& target_keypoints,
                                      const std::vector<Eigen::Vector3d>& source_points, const IcpTarget& target,
                                      const PipelineConfig& config) {
  check_keypoint_config(config);
  RegistrationResult result;
  StageTimings timings;
  if (source_keypoints.size() < config.min_keypoints || target_keypoints.size() < config.min_keypoints) {
    result.failure = Failure::too_few_keypoints;
    result.failure_reason = "too_few_keypoints: " + std::to_string(source_keypoints.size()) + " source and " +
                            std::to_string(target_keypoints.size()) + " target keypoints, at least " +
                            std::to_string(config.min_keypoints) + " needed in each";
    return result;
  }
  RegistrationResult ransac = match_and_ransac(source_keypoints, target_keypoints, config, timings);
  // Below the consensus minimum, a small consensus is tried but must pass the stricter overlap
  // check of the fine ICP (a wrong motion leaves most of the source far from the target).
  const bool small_consensus = !ransac.converged && ransac.failure == Failure::no_consensus &&
                               config.small_consensus_min_inliers > 0 &&
                               ransac.num_inliers >= config.small_consensus_min_inliers;
  if (!ransac.converged && !small_consensus) {
    ransac.timings = timings;
    return ransac;
  }
  const SE3 T = refine_on_keypoints(source_keypoints, target_keypoints, ransac.T_target_source, config, timings);
  // Fig. 2: transform P to P', ICP on the full clouds.
  IcpConfig fine = config.fine_icp;
  if (small_consensus)
    fine.min_close_fitness = std::max(fine.min_close_fitness, config.small_consensus_min_close_fitness);
  result = icp(source_points, target, T, fine);
  timings.fine_icp = result.timings.fine_icp;
  timings.correspondences = result.timings.correspondences;
  timings.solve = result.timings.solve;
  if (small_consensus && !result.converged) {
    ransac.failure_reason += "; the small consensus was not verified by the fine ICP (" + result.failure_reason + ")";
    ransac.timings = timings;
    return ransac;
  }
  result.timings = timings;
  return result;
}

RegistrationResult register_clouds(const cloud::PointCloud& source, const cloud::PointCloud& target,
                                   const PipelineConfig& config, const SE3& initial_guess) {
  if (!(config.voxel_size >= 0.0)) throw Error("register_clouds: voxel_size must be >= 0");
  if (!(config.coarse_retry_scale == 0.0 || config.coarse_retry_scale > 1.0)) {
    throw Error("register_clouds: coarse_retry_scale must be 0 (off) or > 1");
  }
  if (!(config.dense_retry_spacing >= 0.0) || !(config.dense_retry_cell_scale > 0.0)) {
    throw Error("register_clouds: dense_retry_spacing must be >= 0 and dense_retry_cell_scale > 0");
  }
  const auto start = Clock::now();
  StageTimings timings;

  auto stage = Clock::now();
  const cloud::PointCloud source_ds =
      config.voxel_size > 0.0 ? cloud::voxel_downsample(source, config.voxel_size) : source;
  const cloud::PointCloud target_ds =
      config.voxel_size > 0.0 ? cloud::voxel_downsample(target, config.voxel_size) : target;
  timings.downsample = seconds_since(stage);

  RegistrationResult result;
  result.T_target_source = initial_guess;
  const std::size_t min_points = config.fine_icp.min_correspondences;
  if (source_ds.size() < min_points || target_ds.size() < min_points) {
    result.failure = Failure::too_few_points;
    result.failure_reason = "too_few_points: " + std::to_string(source_ds.size()) + " source and " +
                            std::to_string(target_ds.size()) + " target points after downsampling, at least " +
                            std::to_string(min_points) + " needed";
    timings.total = seconds_since(start);
    result.timings = timings;
    return result;
  }

  stage = Clock::now();
  cloud::PointCloud fine_target;
  fine_target.points = thinned(target_ds.points, config.max_fine_points);
  const std::vector<Eigen::Vector3d> fine_source = thinned(source_ds.points, config.max_fine_points);
  const IcpTarget prepared(fine_target, needs_normals(config) ? config.normal_neighbors : 0);
  timings.prepare = seconds_since(stage);
  timings.kdtree = prepared.tree_seconds();
  timings.normals = prepared.normals_seconds();

  if (config.method == Method::voxel_sift) {
    result = register_globally(source_ds, target_ds, fine_source, prepared, config, timings);
  } else {
    result = icp(fine_source, prepared, initial_guess, fine_config(config));
    timings.fine_icp = result.timings.fine_icp;
  }
  timings.correspondences = result.timings.correspondences;
  timings.solve = result.timings.solve;
  timings.total = seconds_since(start);
  result.timings = timings;
  return result;
}

}  // namespace fednav::registration
