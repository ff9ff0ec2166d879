// The ORB feature-based baseline (OpenCV stays inside this file).

#include <fednav/core/cpu_time.hpp>
#include <fednav/core/order_statistics.hpp>
#include <fednav/vision/camera.hpp>
#include <fednav/vision/orb_odometry.hpp>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace fednav::vision {

namespace {

constexpr double kRadToDeg = 57.29577951308232;

// A frame's features; `landmark[i]` is the index of the landmark feature i observes (−1: none).
struct Features {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  std::vector<int> landmark;
  SE3 T_cam_world;  // pose of a keyframe
};

SE3 to_se3(const cv::Mat& R, const cv::Mat& t) {
  Eigen::Matrix3d Re;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      Re(r, c) = R.at<double>(r, c);
    }
  }
  return SE3(SO3(Re), Eigen::Vector3d(t.at<double>(0), t.at<double>(1), t.at<double>(2)));
}

void to_cv(const SE3& T, cv::Mat& rvec, cv::Mat& tvec) {
  const Eigen::Vector3d w = T.rotation().log();
  rvec = (cv::Mat_<double>(3, 1) << w.x(), w.y(), w.z());
  tvec = (cv::Mat_<double>(3, 1) << T.translation().x(), T.translation().y(), T.translation().z());
}

// Two-view geometry of matched pixels: the relative pose [R | t] (|t| = 1) of the second view
// and the RANSAC inlier mask; ok is false when no essential matrix was found.
struct TwoView {
  cv::Mat R, t, mask;
  int inliers = 0;
  bool ok = false;
};

TwoView two_view_pose(const std::vector<cv::Point2d>& p_kf, const std::vector<cv::Point2d>& p_cur, const cv::Mat& K) {
  TwoView v;
  const cv::Mat E = cv::findEssentialMat(p_kf, p_cur, K, cv::RANSAC, 0.999, 1.0, v.mask);
  if (E.rows != 3 || E.cols != 3) {
    return v;
  }
  v.inliers = cv::recoverPose(E, p_kf, p_cur, K, v.R, v.t, v.mask);
  v.ok = true;
  return v;
}

// The inliers of a two-view pose triangulated in the first view's frame and in front of both
// cameras: (match index, point), with each point's parallax angle (deg) and depth.
struct InitialPoints {
  std::vector<std::pair<std::size_t, Eigen::Vector3d>> good;
  std::vector<double> angles, depths;
};

InitialPoints triangulate_inliers(const TwoView& view, const std::vector<cv::Point2d>& p_kf,
                                  const std::vector<cv::Point2d>& p_cur, const cv::Mat& K) {
  // First keyframe = identity, current = [R | t].
  const SE3 T_cur_kf = to_se3(view.R, view.t);
  cv::Mat P0 = cv::Mat::eye(3, 4, CV_64F), P1(3, 4, CV_64F);
  view.R.copyTo(P1(cv::Rect(0, 0, 3, 3)));
  view.t.copyTo(P1(cv::Rect(3, 0, 1, 3)));
  P0 = K * P0;
  P1 = K * P1;
  std::vector<cv::Point2d> a, b;
  std::vector<std::size_t> which;
  for (std::size_t i = 0; i < p_kf.size(); ++i) {
    if (view.mask.at<std::uint8_t>(static_cast<int>(i))) {
      a.push_back(p_kf[i]);
      b.push_back(p_cur[i]);
      which.push_back(i);
    }
  }
  cv::Mat X;
  cv::triangulatePoints(P0, P1, a, b, X);
  InitialPoints out;
  const Eigen::Vector3d centre_cur = T_cur_kf.inverse().translation();
  for (int i = 0; i < X.cols; ++i) {
    const double w = X.at<double>(3, i);
    if (std::abs(w) < 1e-12) {
      continue;
    }
    const Eigen::Vector3d p(X.at<double>(0, i) / w, X.at<double>(1, i) / w, X.at<double>(2, i) / w);
    const Eigen::Vector3d q = T_cur_kf * p;
    if (p.z() <= 0 || q.z() <= 0) {
      continue;
    }
    const double angle = std::acos(std::clamp(p.normalized().dot((p - centre_cur).normalized()), -1.0, 1.0));
    out.angles.push_back(angle * kRadToDeg);
    out.depths.push_back(p.z());
    out.good.push_back({which[static_cast<std::size_t>(i)], p});
  }
  return out;
}

// The best and second-best Hamming distances from descriptor d to the features of `f` within
// `radius` px of (u, v), searched in the 3x3 cells of `grid` (cols x rows cells of `radius` px)
// around it, and the best feature's index (−1: none).
struct DescriptorMatch {
  int best = std::numeric_limits<int>::max(), second = std::numeric_limits<int>::max(), best_i = -1;
};

DescriptorMatch nearest_descriptors(const Features& f, const std::vector<std::vector<int>>& grid, int cols, int rows,
                                    double u, double v, double radius, const cv::Mat& d) {
  const int gx = static_cast<int>(std::floor(u / radius)), gy = static_cast<int>(std::floor(v / radius));
  const double r2 = radius * radius;
  DescriptorMatch m;
  for (int y = std::max(gy - 1, 0); y <= std::min(gy + 1, rows - 1); ++y) {
    for (int x = std::max(gx - 1, 0); x <= std::min(gx + 1, cols - 1); ++x) {
      for (const int i : grid[static_cast<std::size_t>(y * cols + x)]) {
        const cv::Point2f& p = f.keypoints[static_cast<std::size_t>(i)].pt;
        if ((p.x - u) * (p.x - u) + (p.y - v) * (p.y - v) > r2) {
          continue;
        }
        const int h = static_cast<int>(cv::norm(d, f.descriptors.row(i), cv::NORM_HAMMING));
        if (h < m.best) {
          m.second = m.best;
          m.best = h;
          m.best_i = i;
        } else if (h < m.second) {
          m.second = h;
        }
      }
    }
  }
  return m;
}

// Landmark positions and their pixels in a frame, for PnP.
struct Correspondences {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
};

class OrbOdometry final : public VisualOdometry {
 public:
  OrbOdometry(const PinholeCamera& camera, const OrbConfig& config)
      : undistorter_(camera),
        config_(config),
        orb_(cv::ORB::create(config.features, config.scale_factor, config.levels, 31, 0, 2, cv::ORB::HARRIS_SCORE, 31,
                             config.fast_threshold)),
        matcher_(cv::NORM_HAMMING) {
    K_ = (cv::Mat_<double>(3, 3) << camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  }

  FrameResult track(const CameraFrame& frame, const std::optional<SO3>& rotation_prior) override;
  [[nodiscard]] const char* name() const override { return "orb"; }

 private:
  enum class State { empty, initializing, tracking };

  [[nodiscard]] std::vector<cv::DMatch> match(const cv::Mat& query, const cv::Mat& train) const;
  void start(Features f, FrameResult& result);
  void initialise(Features f, FrameResult& result);
  // Makes the triangulated points the map (scaled so that their median depth is 1) and `f` the
  // keyframe, tracking from there.
  void accept_initial_map(Features f, const std::vector<cv::DMatch>& matches, const InitialPoints& points,
                          const SE3& T_cur_kf, FrameResult& result);
  void track_pose(Features f, const std::optional<SO3>& rotation_prior, FrameResult& result);
  // Landmark–feature pairs near where `guess` projects the map's landmarks, searched in a wider
  // window when the first search finds few.
  [[nodiscard]] std::vector<std::pair<int, int>> landmark_pairs(const Features& f, const SE3& guess) const;
  // Links the features that the refined pose (rvec, tvec) reprojects within pnp_reprojection_px to
  // their landmarks, renewing the landmarks' descriptors; returns their count and squared error sum.
  std::pair<int, double> keep_inliers(Features& f, const std::vector<std::pair<int, int>>& pairs,
                                      const Correspondences& c, const cv::Mat& rvec, const cv::Mat& tvec);
  // A new keyframe when the tracked landmarks thin out and the baseline allows triangulation: the
  // features of both frames without landmarks are matched and triangulated.
  void maybe_add_keyframe(Features f, int tracked, FrameResult& result);
  // Triangulates matched features without landmarks between the keyframe and `f` (pose known).
  void add_landmarks(Features& f, const std::vector<cv::DMatch>& matches);
  void add_landmark(const Eigen::Vector3d& p, const cv::Mat& descriptor) {
    landmarks_.push_back(p);
    landmark_descriptors_.push_back(descriptor);
  }
  // Landmark–feature pairs for `f` at the pose guess: every landmark in front of the camera is
  // projected and matched to the features within `radius` px by descriptor (ratio test, one
  // landmark per feature). Returns (landmark, feature) pairs.
  [[nodiscard]] std::vector<std::pair<int, int>> search_by_projection(const Features& f, const SE3& T_cam_world,
                                                                      double radius) const;
  [[nodiscard]] cv::Point2d pixel(const Features& f, int i) const {
    return f.keypoints[static_cast<std::size_t>(i)].pt;
  }
  [[nodiscard]] Eigen::Vector3d ray(const cv::Point2d& p) const {
    const PinholeCamera& c = undistorter_.camera();
    return Eigen::Vector3d((p.x - c.cx) / c.fx, (p.y - c.cy) / c.fy, 1.0).normalized();
  }

  Undistorter undistorter_;
  OrbConfig config_;
  cv::Ptr<cv::ORB> orb_;
  cv::BFMatcher matcher_;
  cv::Mat K_;
  State state_ = State::empty;
  Features keyframe_;
  std::vector<Eigen::Vector3d> landmarks_;  // world = camera frame of the initialisation's first frame
  cv::Mat landmark_descriptors_;            // row i: the latest descriptor that observed landmark i
  SE3 T_world_map_;                         // where the current map's world sits (after a re-initialisation)
  SE3 T_cam_world_, T_cam_world_prev_;      // current and previous frame poses (map frame)
  SE3 T_world_last_good_;
  int init_frames_ = 0;
};

std::vector<cv::DMatch> OrbOdometry::match(const cv::Mat& query, const cv::Mat& train) const {
  std::vector<cv::DMatch> out;
  if (query.empty() || train.empty()) {
    return out;
  }
  std::vector<std::vector<cv::DMatch>> knn;
  matcher_.knnMatch(query, train, knn, 2);
  std::vector<int> used(static_cast<std::size_t>(train.rows), -1);
  for (const auto& m : knn) {
    if (m.empty() || m[0].distance > static_cast<float>(config_.max_hamming)) {
      continue;
    }
    if (m.size() > 1 && m[0].distance > config_.ratio * m[1].distance) {
      continue;
    }
    // One query per train feature: the better match wins.
    int& u = used[static_cast<std::size_t>(m[0].trainIdx)];
    if (u >= 0) {
      if (out[static_cast<std::size_t>(u)].distance <= m[0].distance) {
        continue;
      }
      out[static_cast<std::size_t>(u)] = m[0];
      continue;
    }
    u = static_cast<int>(out.size());
    out.push_back(m[0]);
  }
  return out;
}

void OrbOdometry::start(Features f, FrameResult& result) {
  if (static_cast<int>(f.keypoints.size()) < config_.init_min_inliers) {
    state_ = State::empty;
    result.state = TrackingState::kLost;
    result.message = "too few features (" + std::to_string(f.keypoints.size()) + ")";
    return;
  }
  f.landmark.assign(f.keypoints.size(), -1);
  keyframe_ = std::move(f);
  landmarks_.clear();
  landmark_descriptors_.release();
  state_ = State::initializing;
  init_frames_ = 0;
  result.state = TrackingState::kInitialising;
}

void OrbOdometry::initialise(Features f, FrameResult& result) {
  ++init_frames_;
  const std::vector<cv::DMatch> matches = match(f.descriptors, keyframe_.descriptors);
  result.state = TrackingState::kInitialising;
  result.tracked_points = static_cast<int>(matches.size());
  const bool restart_allowed = init_frames_ > config_.init_max_frames;
  if (static_cast<int>(matches.size()) < config_.init_min_inliers) {
    if (restart_allowed || matches.size() < 20) {
      start(std::move(f), result);
    }
    return;
  }
  std::vector<cv::Point2d> p_kf, p_cur;
  for (const cv::DMatch& m : matches) {
    p_kf.push_back(pixel(keyframe_, m.trainIdx));
    p_cur.push_back(pixel(f, m.queryIdx));
  }
  const TwoView view = two_view_pose(p_kf, p_cur, K_);
  if (!view.ok) {
    return;
  }
  if (view.inliers < config_.init_min_inliers) {
    if (restart_allowed) {
      start(std::move(f), result);
    }
    return;
  }
  InitialPoints points = triangulate_inliers(view, p_kf, p_cur, K_);
  if (static_cast<int>(points.good.size()) < config_.init_min_inliers) {
    return;
  }
  if (upper_median(points.angles, 0.0) < config_.init_min_parallax_deg) {
    if (restart_allowed) {
      start(std::move(f), result);
    }
    return;
  }
  accept_initial_map(std::move(f), matches, points, to_se3(view.R, view.t), result);
}

void OrbOdometry::accept_initial_map(Features f, const std::vector<cv::DMatch>& matches, const InitialPoints& points,
                                     const SE3& T_cur_kf, FrameResult& result) {
  const double s = 1.0 / upper_median(points.depths, 1.0);
  f.landmark.assign(f.keypoints.size(), -1);
  for (const auto& [i, p] : points.good) {
    const cv::DMatch& m = matches[i];
    keyframe_.landmark[static_cast<std::size_t>(m.trainIdx)] = static_cast<int>(landmarks_.size());
    f.landmark[static_cast<std::size_t>(m.queryIdx)] = static_cast<int>(landmarks_.size());
    add_landmark(s * p, f.descriptors.row(m.queryIdx));
  }
  T_world_map_ = T_world_last_good_;
  T_cam_world_ = SE3(T_cur_kf.rotation(), s * T_cur_kf.translation());
  T_cam_world_prev_ = T_cam_world_;
  f.T_cam_world = T_cam_world_;
  keyframe_ = std::move(f);
  state_ = State::tracking;
  result.initialized = true;
  result.keyframe = true;
  result.state = TrackingState::kTracking;
  result.tracked_points = static_cast<int>(points.good.size());
  result.T_world_cam = T_world_map_ * T_cam_world_.inverse();
}

void OrbOdometry::add_landmarks(Features& f, const std::vector<cv::DMatch>& matches) {
  const SE3& T_a = keyframe_.T_cam_world;
  const SE3& T_b = f.T_cam_world;
  const auto projection = [&](const SE3& T) {
    cv::Mat P(3, 4, CV_64F);
    const Eigen::Matrix<double, 3, 4> M = T.matrix3x4();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) {
        P.at<double>(r, c) = M(r, c);
      }
    }
    return cv::Mat(K_ * P);
  };
  std::vector<cv::Point2d> a, b;
  std::vector<const cv::DMatch*> which;
  for (const cv::DMatch& m : matches) {
    if (keyframe_.landmark[static_cast<std::size_t>(m.trainIdx)] < 0 &&
        f.landmark[static_cast<std::size_t>(m.queryIdx)] < 0) {
      a.push_back(pixel(keyframe_, m.trainIdx));
      b.push_back(pixel(f, m.queryIdx));
      which.push_back(&m);
    }
  }
  if (a.empty()) {
    return;
  }
  cv::Mat X;
  cv::triangulatePoints(projection(T_a), projection(T_b), a, b, X);
  const PinholeCamera& c = undistorter_.camera();
  const Eigen::Vector3d centre_a = T_a.inverse().translation(), centre_b = T_b.inverse().translation();
  for (int i = 0; i < X.cols; ++i) {
    const double w = X.at<double>(3, i);
    if (std::abs(w) < 1e-12) {
      continue;
    }
    const Eigen::Vector3d p(X.at<double>(0, i) / w, X.at<double>(1, i) / w, X.at<double>(2, i) / w);
    const Eigen::Vector3d pa = T_a * p, pb = T_b * p;
    if (pa.z() <= 0 || pb.z() <= 0) {
      continue;
    }
    const double angle = std::acos(std::clamp((p - centre_a).normalized().dot((p - centre_b).normalized()), -1.0, 1.0));
    const Eigen::Vector2d ea(c.fx * pa.x() / pa.z() + c.cx - a[static_cast<std::size_t>(i)].x,
                             c.fy * pa.y() / pa.z() + c.cy - a[static_cast<std::size_t>(i)].y);
    const Eigen::Vector2d eb(c.fx * pb.x() / pb.z() + c.cx - b[static_cast<std::size_t>(i)].x,
                             c.fy * pb.y() / pb.z() + c.cy - b[static_cast<std::size_t>(i)].y);
    if (angle * kRadToDeg < config_.keyframe_min_parallax_deg || ea.norm() > config_.pnp_reprojection_px ||
        eb.norm() > config_.pnp_reprojection_px) {
      continue;
    }
    const cv::DMatch& m = *which[static_cast<std::size_t>(i)];
    f.landmark[static_cast<std::size_t>(m.queryIdx)] = static_cast<int>(landmarks_.size());
    add_landmark(p, f.descriptors.row(m.queryIdx));
  }
}

std::vector<std::pair<int, int>> OrbOdometry::search_by_projection(const Features& f, const SE3& T_cam_world,
                                                                   double radius) const {
  const PinholeCamera& c = undistorter_.camera();
  // Features bucketed in cells of `radius` px, so that a landmark looks at 3x3 cells only.
  const int cols = static_cast<int>(std::ceil(c.width / radius)) + 1;
  const int rows = static_cast<int>(std::ceil(c.height / radius)) + 1;
  std::vector<std::vector<int>> grid(static_cast<std::size_t>(cols * rows));
  for (std::size_t i = 0; i < f.keypoints.size(); ++i) {
    const cv::Point2f& p = f.keypoints[i].pt;
    const int gx = std::clamp(static_cast<int>(p.x / radius), 0, cols - 1);
    const int gy = std::clamp(static_cast<int>(p.y / radius), 0, rows - 1);
    grid[static_cast<std::size_t>(gy * cols + gx)].push_back(static_cast<int>(i));
  }
  std::vector<int> best_landmark(f.keypoints.size(), -1);
  std::vector<int> best_distance(f.keypoints.size(), std::numeric_limits<int>::max());
  for (int id = 0; id < static_cast<int>(landmarks_.size()); ++id) {
    const Eigen::Vector3d q = T_cam_world * landmarks_[static_cast<std::size_t>(id)];
    if (q.z() <= 1e-6) {
      continue;
    }
    const double u = c.fx * q.x() / q.z() + c.cx, v = c.fy * q.y() / q.z() + c.cy;
    if (u < -radius || v < -radius || u > c.width + radius || v > c.height + radius) {
      continue;
    }
    const auto [best, second, best_i] =
        nearest_descriptors(f, grid, cols, rows, u, v, radius, landmark_descriptors_.row(id));
    if (best_i < 0 || best > config_.max_hamming ||
        (second != std::numeric_limits<int>::max() && best > config_.ratio * static_cast<float>(second))) {
      continue;
    }
    // One landmark per feature: the closer descriptor wins.
    if (best < best_distance[static_cast<std::size_t>(best_i)]) {
      best_distance[static_cast<std::size_t>(best_i)] = best;
      best_landmark[static_cast<std::size_t>(best_i)] = id;
    }
  }
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t i = 0; i < best_landmark.size(); ++i) {
    if (best_landmark[i] >= 0) {
      pairs.emplace_back(best_landmark[i], static_cast<int>(i));
    }
  }
  return pairs;
}

std::vector<std::pair<int, int>> OrbOdometry::landmark_pairs(const Features& f, const SE3& guess) const {
  // Every landmark of the map, not only those of the latest keyframe, is searched near where the
  // guess projects it: landmarks that a keyframe did not re-observe stay in use while they are in
  // view, so the tracked set does not thin out from keyframe to keyframe. A wider window when the
  // guess is poor (a sudden change of motion).
  std::vector<std::pair<int, int>> pairs = search_by_projection(f, guess, config_.search_radius_px);
  if (static_cast<int>(pairs.size()) < 2 * config_.min_tracked) {
    pairs = search_by_projection(f, guess, 4.0 * config_.search_radius_px);
  }
  return pairs;
}

std::pair<int, double> OrbOdometry::keep_inliers(Features& f, const std::vector<std::pair<int, int>>& pairs,
                                                 const Correspondences& c, const cv::Mat& rvec, const cv::Mat& tvec) {
  std::vector<cv::Point2d> projected;
  cv::projectPoints(c.object, rvec, tvec, K_, cv::noArray(), projected);
  double sq = 0;
  int count = 0;
  const double max_sq = config_.pnp_reprojection_px * config_.pnp_reprojection_px;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const cv::Point2d d = projected[k] - c.image[k];
    if (d.dot(d) > max_sq) {
      continue;
    }
    sq += d.dot(d);
    ++count;
    const auto [id, i] = pairs[k];
    f.landmark[static_cast<std::size_t>(i)] = id;
    f.descriptors.row(i).copyTo(landmark_descriptors_.row(id));
  }
  return {count, sq};
}

void OrbOdometry::maybe_add_keyframe(Features f, int tracked, FrameResult& result) {
  if (tracked >= config_.keyframe_below) {
    return;
  }
  const double baseline = (T_cam_world_.inverse().translation() - keyframe_.T_cam_world.inverse().translation()).norm();
  if (baseline > 0.02) {  // 2 % of the median depth of the initial map
    add_landmarks(f, match(f.descriptors, keyframe_.descriptors));
    keyframe_ = std::move(f);
    result.keyframe = true;
  }
}

void OrbOdometry::track_pose(Features f, const std::optional<SO3>& rotation_prior, FrameResult& result) {
  f.landmark.assign(f.keypoints.size(), -1);
  // Constant-motion guess (rotation from the prior when given).
  SE3 T_cur_prev = T_cam_world_ * T_cam_world_prev_.inverse();
  if (rotation_prior) {
    T_cur_prev.rotation() = rotation_prior->inverse();
  }
  const SE3 guess = T_cur_prev * T_cam_world_;
  const std::vector<std::pair<int, int>> pairs = landmark_pairs(f, guess);
  if (static_cast<int>(pairs.size()) < config_.min_tracked) {
    result.state = TrackingState::kLost;
    result.message = "too few landmark matches (" + std::to_string(pairs.size()) + ")";
    state_ = State::empty;
    return;
  }
  Correspondences c;
  for (const auto& [id, i] : pairs) {
    const Eigen::Vector3d& p = landmarks_[static_cast<std::size_t>(id)];
    c.object.emplace_back(p.x(), p.y(), p.z());
    c.image.push_back(pixel(f, i));
  }
  cv::Mat rvec, tvec, inliers;
  to_cv(guess, rvec, tvec);
  const bool ok =
      cv::solvePnPRansac(c.object, c.image, K_, cv::noArray(), rvec, tvec, true, 200,
                         static_cast<float>(config_.pnp_reprojection_px), 0.99, inliers, cv::SOLVEPNP_ITERATIVE);
  if (!ok || inliers.rows < config_.min_tracked) {
    result.state = TrackingState::kLost;
    result.message = "PnP found " + std::to_string(ok ? inliers.rows : 0) + " inliers";
    state_ = State::empty;
    return;
  }
  // RANSAC's pose comes from a minimal set: refine it on all inliers (Levenberg–Marquardt).
  Correspondences in;
  for (int k = 0; k < inliers.rows; ++k) {
    in.object.push_back(c.object[static_cast<std::size_t>(inliers.at<int>(k))]);
    in.image.push_back(c.image[static_cast<std::size_t>(inliers.at<int>(k))]);
  }
  cv::solvePnPRefineLM(in.object, in.image, K_, cv::noArray(), rvec, tvec);
  // Inliers of the refined pose; they keep their landmark links and renew its descriptor.
  const auto [count, sq] = keep_inliers(f, pairs, c, rvec, tvec);
  if (count < config_.min_tracked) {
    result.state = TrackingState::kLost;
    result.message = std::to_string(count) + " inliers after refinement";
    state_ = State::empty;
    return;
  }
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  T_cam_world_prev_ = T_cam_world_;
  T_cam_world_ = to_se3(R, tvec);
  f.T_cam_world = T_cam_world_;
  result.residual = std::sqrt(sq / count);
  result.tracked_points = count;
  result.initialized = true;
  result.state = TrackingState::kTracking;
  result.T_world_cam = T_world_map_ * T_cam_world_.inverse();
  maybe_add_keyframe(std::move(f), count, result);
}

FrameResult OrbOdometry::track(const CameraFrame& frame, const std::optional<SO3>& rotation_prior) {
  const double t0 = thread_cpu_seconds();
  FrameResult result;
  result.time = frame.time;
  const ImageF undistorted = undistorter_.apply(frame);
  cv::Mat image(undistorted.height, undistorted.width, CV_8U);
  for (std::size_t i = 0; i < undistorted.data.size(); ++i) {
    image.data[i] = static_cast<std::uint8_t>(std::clamp(undistorted.data[i] + 0.5f, 0.0f, 255.0f));
  }
  Features f;
  orb_->detectAndCompute(image, cv::noArray(), f.keypoints, f.descriptors);
  switch (state_) {
    case State::empty:
      start(std::move(f), result);
      break;
    case State::initializing:
      initialise(std::move(f), result);
      break;
    case State::tracking:
      track_pose(std::move(f), rotation_prior, result);
      break;
  }
  if (result.tracking_ok()) {
    T_world_last_good_ = result.T_world_cam;
  } else {
    result.T_world_cam = T_world_last_good_;
  }
  result.seconds = thread_cpu_seconds() - t0;
  return result;
}

}  // namespace

std::unique_ptr<VisualOdometry> make_orb_odometry(const PinholeCamera& camera, const OrbConfig& config) {
  return std::make_unique<OrbOdometry>(camera, config);
}

}  // namespace fednav::vision
