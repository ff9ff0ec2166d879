// End-to-end properties of the pipeline on small simulated datasets (the office, zigzag path, its
// first seconds: the still start and the first metres of motion).
#include "support/test_data.hpp"

#include <fednav/core/error.hpp>
#include <fednav/io/dataset.hpp>
#include "pipeline/visual_front_end.hpp"

#include <fednav/pipeline/initial_state.hpp>
#include <fednav/pipeline/run.hpp>
#include <fednav/sim/simulator.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace fednav::pipeline {
namespace {

// Simulates `seconds` of the office zigzag into a fresh folder named after the test.
io::Dataset simulate(const std::string& name, double seconds, bool camera, bool lidar, bool imu = true) {
  sim::SimulationConfig config;
  config.sensors.use_imu = imu;
  config.duration = seconds;
  config.pictures = false;
  config.sensors.use_camera = camera;
  config.sensors.use_lidar = lidar;
  // A small camera keeps the test fast; the pipeline only reads intrinsics and poses here.
  config.sensors.camera.width = 160;
  config.sensors.camera.height = 120;
  config.sensors.camera.fx = config.sensors.camera.fy = 115.0;
  config.sensors.camera.cx = 80.0;
  config.sensors.camera.cy = 60.0;
  const std::string dir = test::scratch_dir("pipeline_" + name);
  (void)sim::simulate(config, dir);
  return io::Dataset::open(dir);
}

TEST(InitialState, StartsAtTheGroundTruthPoseLevelledByTheImu) {
  const io::Dataset data = simulate("initial", 6.0, false, false);
  const InitialState init = initial_state(data);
  const auto gt = groundtruth_at(data, init.state.time);
  ASSERT_TRUE(gt.has_value());
  EXPECT_EQ(init.heading_source, "groundtruth");
  EXPECT_LT((init.state.p_nav - gt->T_world_body.translation()).norm(), 1e-9);
  // Levelling with a biased MEMS accelerometer: tilt within a few mrad of the truth.
  EXPECT_LT((init.state.R_nav_body.inverse() * gt->T_world_body.rotation()).angle(), 0.01);
  EXPECT_GE(init.still_window.duration(), 1.0);
}

TEST(InitialState, WithoutAnImuStartsAtTheGroundTruthBeforeTheFirstScan) {
  const io::Dataset data = simulate("no_imu", 2.0, false, true, false);
  const InitialState init = initial_state(data);
  ASSERT_FALSE(data.lidar_index().empty());
  EXPECT_LT(init.state.time, data.lidar_index().front().time);
  EXPECT_EQ(init.position_source, "groundtruth");
  const auto gt = groundtruth_at(data, data.lidar_index().front().time);
  ASSERT_TRUE(gt.has_value());
  EXPECT_LT((init.state.p_nav - gt->T_world_body.translation()).norm(), 1e-6);
}

// A VO that reports the true camera poses shrunk by a factor: what run_visual must undo.
class ShrunkTruthOdometry final : public vision::VisualOdometry {
 public:
  ShrunkTruthOdometry(const io::Dataset& data, double shrink, double sigma = 0.0)
      : data_(data), shrink_(shrink), sigma_(sigma) {}
  vision::FrameResult track(const CameraFrame& frame, const std::optional<SO3>&) override {
    const SE3 T_body_cam = data_.sensors().camera->T_body_sensor;
    const SE3 T_nav_cam = groundtruth_at(data_, frame.time).value().T_world_body * T_body_cam;
    if (!first_) first_ = T_nav_cam;
    const SE3 T_w_cam = first_->inverse() * T_nav_cam;
    vision::FrameResult r;
    r.time = frame.time;
    r.initialized = true;
    r.state = vision::TrackingState::kTracking;
    r.T_world_cam = SE3(T_w_cam.rotation(), shrink_ * T_w_cam.translation());
    r.covariance = sigma_ * sigma_ * Eigen::Matrix<double, 6, 6>::Identity();
    return r;
  }
  const char* name() const override { return "shrunk-truth"; }

 private:
  const io::Dataset& data_;
  double shrink_;
  double sigma_;  // of each pose parameter, VO units
  std::optional<SE3> first_;
};

TEST(VisualFrontEnd, RecoversTheScaleAndTheBodyVelocity) {
  const io::Dataset data = simulate("visual", 12.0, true, false);
  const SE3 T_body_cam = data.sensors().camera->T_body_sensor;
  const SE3 T0 = groundtruth_at(data, data.camera_index().front().time)->T_world_body;
  VisualFrontEnd front(std::make_unique<ShrunkTruthOdometry>(data, 0.25), T_body_cam, VisualFrontEndConfig{}, T0);
  std::size_t fixes = 0;
  double worst_velocity = 0.0, worst_position = 0.0;
  for (std::size_t i = 0; i < data.camera_index().size(); ++i) {
    const CameraFrame frame = data.load_camera_frame(i);
    const NavState gt = *groundtruth_at(data, frame.time);  // the metric reference: the truth itself
    const VisualStep step = front.process(frame, std::nullopt, gt.T_world_body, Eigen::Vector3d::Zero());
    ASSERT_TRUE(step.T_nav_body.has_value());
    // No fix before the reference has covered min_scale_path, none with a wrong scale after.
    if (step.fix) {
      ASSERT_TRUE(front.scale().has_value()) << "a fix before the scale is known, frame " << i;
      ASSERT_TRUE(step.fix->tracking_ok);
      const NavState at = *groundtruth_at(data, step.fix->time);
      const Eigen::Vector3d v_body = at.T_world_body.rotation().inverse() * at.v_world;
      worst_velocity = std::max(worst_velocity, (step.fix->velocity - v_body).norm());
      ++fixes;
    }
    if (front.scale())
      worst_position =
          std::max(worst_position, (step.T_nav_body->translation() - gt.T_world_body.translation()).norm());
  }
  ASSERT_TRUE(front.scale().has_value());
  EXPECT_NEAR(*front.scale(), 4.0, 1e-6);
  EXPECT_GT(fixes, 10u);
  // A 0.1 s finite difference of a smooth path at ≤ 0.5 m/s: mm/s-level differences (the
  // angular rate passed is zero, so the lever-arm term is left out: a few mm/s more).
  EXPECT_LT(worst_velocity, 0.03);
  // Once the scale is fixed the VO-alone trajectory follows the truth: the provisional scale before
  // it is the running ratio of the two paths, which is exact for a VO without noise.
  EXPECT_LT(worst_position, 1e-6);
}

// The fix's covariance: two end poses of σ 1e-3 VO units each, ×4 m per unit over the 0.1 s span,
// plus the floor; none without the switch; a frame the photometric calibration does not fit is lost.
TEST(VisualFrontEnd, VelocityCovarianceFromThePosesAndCalibrationMismatchIsLost) {
  const io::Dataset data = simulate("visual_cov", 12.0, true, false);
  const SE3 T_body_cam = data.sensors().camera->T_body_sensor;
  const SE3 T0 = groundtruth_at(data, data.camera_index().front().time)->T_world_body;
  VisualFrontEndConfig with;
  with.velocity_covariance = true;
  VisualFrontEnd on(std::make_unique<ShrunkTruthOdometry>(data, 0.25, 1e-3), T_body_cam, with, T0);
  VisualFrontEnd off(std::make_unique<ShrunkTruthOdometry>(data, 0.25, 1e-3), T_body_cam, VisualFrontEndConfig{}, T0);
  // A vignette for another image size: every frame is lost, saying why.
  VisualFrontEnd mismatched(std::make_unique<ShrunkTruthOdometry>(data, 0.25), T_body_cam, VisualFrontEndConfig{}, T0,
                            vision::PhotometricCalibration({}, std::vector<float>(64 * 48, 1.0f), 64, 48));
  int fixes = 0;
  for (std::size_t i = 0; i < data.camera_index().size(); ++i) {
    const CameraFrame frame = data.load_camera_frame(i);
    const SE3 T_ref = groundtruth_at(data, frame.time)->T_world_body;
    const VisualStep a = on.process(frame, std::nullopt, T_ref, Eigen::Vector3d::Zero());
    const VisualStep b = off.process(frame, std::nullopt, T_ref, Eigen::Vector3d::Zero());
    ASSERT_EQ(a.fix.has_value(), b.fix.has_value());
    if (a.fix) {
      const double dt = 3.0 / data.sensors().camera->rate_hz;
      const double expected = std::pow(4.0 / dt, 2) * 2e-6 + std::pow(with.velocity_sigma_floor, 2);
      EXPECT_NEAR(a.fix->covariance(0, 0), expected, 1e-3 * expected);
      EXPECT_NEAR(a.fix->covariance(2, 1), 0.0, 1e-9);
      EXPECT_TRUE(b.fix->covariance.isZero(0.0));
      ++fixes;
    }
    if (i == 0) {
      const VisualStep c = mismatched.process(frame, std::nullopt, T_ref, Eigen::Vector3d::Zero());
      EXPECT_FALSE(c.frame.tracking_ok());
      EXPECT_NE(c.frame.message.find("the vignette is 64x48, the frame 160x120"), std::string::npos) << c.frame.message;
    }
  }
  EXPECT_GT(fixes, 10);
}

// The whole run on 25 s of the zigzag with IMU and LiDAR (no camera): the LiDAR odometry follows
// the truth, the INS aided by it does at least as well and far better than the free INS, the
// visual methods are skipped with a note, and the files and the JSON object say so.
TEST(Run, LidarAndInertialMethodsEndToEnd) {
  const io::Dataset data = simulate("run_lidar", 25.0, false, true);
  RunConfig config;
  config.methods = parse_methods("ins,lidar,lidar-ins,centralized,visual");
  const RunResult result = run(data, config);
  ASSERT_EQ(result.methods.size(), 5u);
  auto find = [&](Method m) -> const MethodRun& {
    for (const MethodRun& r : result.methods)
      if (r.method == m) return r;
    throw Error("method missing from the result");
  };
  const MethodRun& ins = find(Method::kIns);
  const MethodRun& lidar = find(Method::kLidar);
  const MethodRun& lidar_ins = find(Method::kLidarIns);
  const MethodRun& centralized = find(Method::kCentralized);
  const MethodRun& visual = find(Method::kVisual);
  for (const MethodRun* r : {&ins, &lidar, &lidar_ins, &centralized}) {
    ASSERT_TRUE(r->ran) << to_string(r->method) << ": " << r->note;
    ASSERT_TRUE(r->metrics.has_value()) << to_string(r->method) << ": " << r->note;
    // the inertial methods start at the end of the still window (5 s of the 25)
    EXPECT_GT(r->metrics->coverage, 0.7) << to_string(r->method);
    std::cout << to_string(r->method) << ": mean " << r->metrics->horizontal.mean << " m\n";
  }
  EXPECT_FALSE(visual.ran);
  EXPECT_NE(visual.note.find("skipped"), std::string::npos) << visual.note;
  // ~8 m of driving in the office: a scan-to-map odometry stays within centimetres.
  EXPECT_LT(lidar.metrics->horizontal.mean, 0.10);
  // The aided INS is not worse than its aid (10 % slack for the filter's lag), and a MEMS INS alone
  // has drifted by metres after 20 s of motion.
  EXPECT_LT(lidar_ins.metrics->horizontal.mean, 1.1 * lidar.metrics->horizontal.mean + 0.01);
  EXPECT_LT(centralized.metrics->horizontal.mean, 1.1 * lidar.metrics->horizontal.mean + 0.01);
  EXPECT_GT(ins.metrics->horizontal.mean, 5.0 * lidar_ins.metrics->horizontal.mean);

  const std::string out = test::scratch_dir("pipeline_run_lidar_out");
  write_run(result, out);
  for (const char* name : {"ins", "lidar", "lidar-ins", "centralized"})
    EXPECT_TRUE(std::filesystem::exists(out + "/" + name + ".tum")) << name;
  EXPECT_FALSE(std::filesystem::exists(out + "/visual.tum"));
  const nlohmann::json j = nlohmann::json::parse(metrics_json(result));
  EXPECT_NEAR(j["methods"]["lidar"]["mean"].get<double>(), lidar.metrics->horizontal.mean, 1e-12);
  EXPECT_TRUE(j["methods"]["centralized"].contains("p95"));
  EXPECT_FALSE(j["methods"]["visual"]["ran"].get<bool>());
}

// The paper's LiDAR odometry (scan to keyframe by the Fig. 2 pipeline) as a method of the run and
// of `fednav run`, alone and under the federated filter, on 15 s of the zigzag (8 s of motion).
TEST(Run, PaperLidarOdometryAloneAndFederated) {
  const io::Dataset data = simulate("run_lidar_paper", 15.0, false, true);
  RunConfig config;
  config.methods = parse_methods("lidar-paper,federated-paper");
  const RunResult result = run(data, config);
  ASSERT_EQ(result.methods.size(), 2u);
  const MethodRun& paper = result.methods[0];
  const MethodRun& federated = result.methods[1];
  for (const MethodRun* r : {&paper, &federated}) {
    ASSERT_TRUE(r->ran && r->metrics) << to_string(r->method) << ": " << r->note;
    std::cout << to_string(r->method) << ": mean " << r->metrics->horizontal.mean << " m, p95 "
              << r->metrics->horizontal.p95 << " m; " << r->note << "\n";
  }
  EXPECT_NE(paper.note.find("Fig. 2"), std::string::npos) << paper.note;
  // Measured 0.008 m mean, 0.017 m p95; every scan registered through the keypoint stages.
  EXPECT_LT(paper.metrics->horizontal.mean, 0.03);
  EXPECT_LT(paper.metrics->horizontal.p95, 0.06);
  EXPECT_LT(paper.stats.lidar_icp_only, paper.stats.scan_seconds.size() / 10) << paper.note;
  EXPECT_LT(federated.metrics->horizontal.mean, 1.1 * paper.metrics->horizontal.mean + 0.01);

  // the same through the command line, when it is built (not in the sanitizer build)
  const std::string binary = std::string(FEDNAV_BINARY_DIR) + "/fednav";
  if (!std::filesystem::exists(binary)) GTEST_SKIP() << binary << " not built: the command-line run is not checked";
  const std::string out = test::scratch_dir("pipeline_run_lidar_paper_cli");
  const std::string command = binary + " run --dataset " + data.root() + " --methods lidar-paper --json --out " + out +
                              " >" + out + "/stdout 2>/dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream file(out + "/stdout");
  const nlohmann::json j = nlohmann::json::parse(file);
  EXPECT_NEAR(j["methods"]["lidar-paper"]["mean"].get<double>(), paper.metrics->horizontal.mean, 1e-9);
  EXPECT_TRUE(std::filesystem::exists(out + "/lidar-paper.tum"));
}

}  // namespace
}  // namespace fednav::pipeline
