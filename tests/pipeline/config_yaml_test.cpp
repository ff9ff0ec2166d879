#include <fednav/core/error.hpp>
#include <fednav/pipeline/config_yaml.hpp>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fednav::pipeline {
namespace {

// The message of the FileError that parsing `text` throws (fails the test when none).
std::string parse_error(const std::string& text) {
  try {
    (void)parse_config(text, "test.yaml");
  } catch (const FileError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return "";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(ConfigYaml, DefaultsWrittenThenReadAreTheDefaults) {
  const ConfigFile defaults;
  const ConfigFile back = parse_config(to_yaml(defaults), "defaults.yaml");
  // Writing what was read gives the same text: every field took its value back.
  EXPECT_EQ(to_yaml(back), to_yaml(defaults));
  // ... and some nested fields and enums, compared directly.
  EXPECT_EQ(back.run.methods, defaults.run.methods);
  EXPECT_EQ(back.run.federated_mode, defaults.run.federated_mode);
  EXPECT_EQ(back.run.navigator.lidar.map.voxel_size, defaults.run.navigator.lidar.map.voxel_size);
  EXPECT_EQ(back.run.navigator.lidar.icp.kernel_factor, defaults.run.navigator.lidar.icp.kernel_factor);
  EXPECT_EQ(back.run.navigator.lidar.icp.degeneracy.min_translation_eigenvalue,
            defaults.run.navigator.lidar.icp.degeneracy.min_translation_eigenvalue);
  EXPECT_EQ(back.run.navigator.filter.error_model, defaults.run.navigator.filter.error_model);
  EXPECT_EQ(back.run.navigator.nonholonomic_rate, defaults.run.navigator.nonholonomic_rate);
  EXPECT_EQ(back.run.navigator.filter.lidar.drift_model, defaults.run.navigator.filter.lidar.drift_model);
  EXPECT_EQ(back.run.navigator.filter.imu_noise.gyro_noise_density,
            defaults.run.navigator.filter.imu_noise.gyro_noise_density);
  EXPECT_EQ(back.run.navigator.filter.strapdown.hold_vertical, defaults.run.navigator.filter.strapdown.hold_vertical);
  EXPECT_EQ(back.run.navigator.direct.tracking.huber_threshold, defaults.run.navigator.direct.tracking.huber_threshold);
  EXPECT_EQ(back.run.navigator.visual_odometry, defaults.run.navigator.visual_odometry);
  EXPECT_EQ(back.registration.fine_icp.method, defaults.registration.fine_icp.method);
  EXPECT_EQ(back.registration.fine_icp.final_correspondence_distance,
            defaults.registration.fine_icp.final_correspondence_distance);
  ASSERT_TRUE(back.registration.fallback_matching.has_value());
  EXPECT_EQ(back.registration.fallback_matching->ratio, defaults.registration.fallback_matching->ratio);
  EXPECT_EQ(back.registration.ransac.seed, defaults.registration.ransac.seed);
  EXPECT_EQ(back.features.voxel_sift.mass, defaults.features.voxel_sift.mass);
  EXPECT_EQ(back.features.iss.weighting, defaults.features.iss.weighting);
}

TEST(ConfigYaml, ChangedSettingsRoundTrip) {
  ConfigFile c;
  c.run.navigator.filter.error_model = ins::ErrorModelKind::k12;  // the paper's, with its held vertical
  c.run.navigator.filter.strapdown.hold_vertical = true;
  c.run.navigator.filter.lidar.drift_model = fusion::LidarDriftModel::kDistanceWalk;
  c.run.navigator.lidar.map.voxel_size = 0.37;
  c.run.navigator.direct.depth.intensity_sigma = 3.3f;
  c.run.methods = {Method::kLidar, Method::kFederated};
  c.registration.fallback_matching.reset();
  c.registration.fine_icp.kernel = registration::RobustKernel::geman_mcclure;
  c.features.voxel_sift.viewpoint = Eigen::Vector3d(0.1, -2.0, 1e-7);
  const ConfigFile back = parse_config(to_yaml(c), "changed.yaml");
  EXPECT_EQ(back.run.navigator.filter.error_model, ins::ErrorModelKind::k12);
  EXPECT_EQ(back.run.navigator.filter.lidar.drift_model, fusion::LidarDriftModel::kDistanceWalk);
  EXPECT_EQ(back.run.navigator.lidar.map.voxel_size, 0.37);
  EXPECT_EQ(back.run.navigator.direct.depth.intensity_sigma, 3.3f);
  EXPECT_EQ(back.run.methods, c.run.methods);
  EXPECT_FALSE(back.registration.fallback_matching.has_value());
  EXPECT_EQ(back.registration.fine_icp.kernel, registration::RobustKernel::geman_mcclure);
  EXPECT_EQ(back.features.voxel_sift.viewpoint, c.features.voxel_sift.viewpoint);
  EXPECT_EQ(to_yaml(back), to_yaml(c));
}

TEST(ConfigYaml, AFileChangingOneNestedValueChangesExactlyThat) {
  const ConfigFile c = parse_config("navigator:\n  lidar:\n    map:\n      voxel_size: 0.8\n", "one.yaml");
  EXPECT_EQ(c.run.navigator.lidar.map.voxel_size, 0.8);
  ConfigFile expected;
  expected.run.navigator.lidar.map.voxel_size = 0.8;
  EXPECT_EQ(to_yaml(c), to_yaml(expected));
  EXPECT_NE(to_yaml(c), to_yaml(ConfigFile{}));
}

TEST(ConfigYaml, EnumsAndListsByName) {
  const ConfigFile c = parse_config(
      "run:\n  methods: [lidar, federated-classic]\n  federated_mode: classic\n"
      "navigator:\n  filter:\n    error_model: 15-state\n"
      "    strapdown: {hold_vertical: false}\n"
      "registration:\n  method: icp-plane\n  fallback_matching: null\n"
      "features:\n  method: iss\n  iss: {weighting: inverse-distance}\n",
      "enums.yaml");
  EXPECT_EQ(c.run.methods, (std::vector<Method>{Method::kLidar, Method::kFederatedClassic}));
  EXPECT_EQ(c.run.federated_mode, "classic");
  EXPECT_EQ(c.run.navigator.filter.error_model, ins::ErrorModelKind::k15);
  EXPECT_EQ(c.registration.method, registration::Method::icp_plane);
  EXPECT_FALSE(c.registration.fallback_matching.has_value());
  EXPECT_EQ(c.features.method, "iss");
  EXPECT_EQ(c.features.iss.weighting, features::IssWeighting::inverse_distance);
  EXPECT_EQ(parse_config("run: {methods: all}\n", "all.yaml").run.methods, all_methods());
}

// The LiDAR odometry's mode switch: the paper's scan-to-keyframe Fig. 2 registration, its
// keyframes and its pipeline settings, under navigator.lidar; a mode not known is refused.
TEST(ConfigYaml, LidarOdometryModeAndItsSettings) {
  const ConfigFile c = parse_config(
      "navigator:\n  lidar:\n    mode: paper\n    scan_to_scan:\n      keyframe_distance: 0\n"
      "      registration: {keypoints: {voxel_size: 0.2}, fine_icp: {max_iterations: 30}}\n",
      "paper.yaml");
  EXPECT_EQ(c.run.navigator.lidar.mode, lidar::OdometryMode::kPaper);
  EXPECT_EQ(c.run.navigator.lidar.scan_to_scan.keyframe_distance, 0.0);
  EXPECT_EQ(c.run.navigator.lidar.scan_to_scan.registration.keypoints.voxel_size, 0.2);
  EXPECT_EQ(c.run.navigator.lidar.scan_to_scan.registration.fine_icp.max_iterations, 30);
  EXPECT_EQ(ConfigFile{}.run.navigator.lidar.mode, lidar::OdometryMode::kScanToMap);
  EXPECT_TRUE(contains(parse_error("navigator: {lidar: {mode: kiss}}\n"), "navigator.lidar.mode"));
  EXPECT_TRUE(contains(parse_error("navigator: {lidar: {scan_to_scan: {max_correction: 0}}}\n"),
                       "navigator.lidar.scan_to_scan.max_correction"));
}

TEST(ConfigYaml, EnumNamesAreTheModulesNames) {
  for (fusion::MainFilterMode mode : fusion::all_main_filter_modes()) {
    const std::string name = fusion::to_string(mode);
    const ConfigFile c = parse_config("run: {federated_mode: " + name + "}", "m.yaml");
    EXPECT_EQ(fusion::parse_main_filter_mode(c.run.federated_mode), mode) << name;
  }
  for (const char* name : {"voxel-sift", "icp", "icp-plane"}) {
    EXPECT_EQ(parse_config(std::string("registration: {method: ") + name + "}", "m.yaml").registration.method,
              registration::parse_method(name));
  }
}

TEST(ConfigYaml, UnknownKeysAreRefusedWithTheirPath) {
  std::string e = parse_error("navigator:\n  lidar:\n    map:\n      voxel_sise: 0.8\n");
  EXPECT_TRUE(contains(e, "test.yaml")) << e;
  EXPECT_TRUE(contains(e, "navigator.lidar.map.voxel_sise")) << e;
  EXPECT_TRUE(contains(e, "voxel_size")) << e;  // the known keys are listed
  e = parse_error("navigatr:\n  use_imu: true\n");
  EXPECT_TRUE(contains(e, "'navigatr'")) << e;
  e = parse_error("registration:\n  fine_icp:\n    degeneracy:\n      min_rotation: 1\n");
  EXPECT_TRUE(contains(e, "registration.fine_icp.degeneracy.min_rotation")) << e;
}

TEST(ConfigYaml, WrongTypesAreRefusedWithPathAndValue) {
  std::string e = parse_error("navigator:\n  lidar:\n    max_range: far\n");
  EXPECT_TRUE(contains(e, "navigator.lidar.max_range")) << e;
  EXPECT_TRUE(contains(e, "'far'")) << e;
  e = parse_error("navigator:\n  lidar:\n    min_points: 12.5\n");
  EXPECT_TRUE(contains(e, "navigator.lidar.min_points")) << e;
  EXPECT_TRUE(contains(e, "12.5")) << e;
  e = parse_error("navigator:\n  closed_loop: maybe\n");
  EXPECT_TRUE(contains(e, "navigator.closed_loop")) << e;
  e = parse_error("run:\n  federated_mode: kalman\n");
  EXPECT_TRUE(contains(e, "run.federated_mode")) << e;
  EXPECT_TRUE(contains(e, "hybrid")) << e;  // names the valid ones
  e = parse_error("navigator:\n  lidar:\n    map: 3\n");
  EXPECT_TRUE(contains(e, "navigator.lidar.map")) << e;
  e = parse_error("run:\n  methods: [lidar, kalman]\n");
  EXPECT_TRUE(contains(e, "run.methods")) << e;
  EXPECT_TRUE(contains(e, "kalman")) << e;
  e = parse_error("features:\n  voxel_sift:\n    viewpoint: [1, 2]\n");
  EXPECT_TRUE(contains(e, "features.voxel_sift.viewpoint")) << e;
}

TEST(ConfigYaml, OutOfRangeValuesAreRefusedWithPathAndValue) {
  std::string e = parse_error("navigator:\n  lidar:\n    map:\n      voxel_size: -0.5\n");
  EXPECT_TRUE(contains(e, "navigator.lidar.map.voxel_size")) << e;
  EXPECT_TRUE(contains(e, "-0.5")) << e;
  EXPECT_TRUE(contains(e, "> 0")) << e;
  e = parse_error("registration:\n  ransac:\n    min_inliers: -3\n");
  EXPECT_TRUE(contains(e, "registration.ransac.min_inliers")) << e;
  EXPECT_TRUE(contains(e, "-3")) << e;
  e = parse_error("navigator:\n  filter:\n    faults:\n      window_probability: 1.5\n");
  EXPECT_TRUE(contains(e, "navigator.filter.faults.window_probability")) << e;
  e = parse_error("run:\n  federated_mode: wls\n");
  EXPECT_TRUE(contains(e, "run.federated_mode")) << e;
  e = parse_error("features:\n  voxel_sift:\n    levels: 12\n");
  EXPECT_TRUE(contains(e, "features.voxel_sift.levels")) << e;
  e = parse_error("navigator:\n  max_latency: .nan\n");
  EXPECT_TRUE(contains(e, "navigator.max_latency")) << e;
}

TEST(ConfigYaml, RelationsAreCheckedByTheModules) {
  // Each value alone is in range; the odometry refuses max_range below min_range.
  const std::string e = parse_error("navigator:\n  lidar:\n    min_range: 5\n    max_range: 2\n");
  EXPECT_TRUE(contains(e, "navigator.lidar")) << e;
}

TEST(ConfigYaml, EmptyAndMalformedFiles) {
  EXPECT_EQ(to_yaml(parse_config("", "empty.yaml")), to_yaml(ConfigFile{}));
  EXPECT_EQ(to_yaml(parse_config("navigator:\n", "empty-section.yaml")), to_yaml(ConfigFile{}));
  EXPECT_TRUE(contains(parse_error("navigator: [1, 2\n"), "test.yaml")) << "malformed YAML";
  EXPECT_TRUE(contains(parse_error("- 1\n- 2\n"), "test.yaml")) << "not a mapping";
  EXPECT_THROW((void)read_config("/nonexistent/fednav.yaml"), FileError);
}

TEST(ConfigYaml, SectionsAloneAreReadableFiles) {
  RunConfig run;
  run.output_rate = 7.5;
  run.navigator.lidar.relocalisation.max_gap = 0.9;
  const ConfigFile back = parse_config(to_yaml(run), "run.yaml");
  EXPECT_EQ(back.run.output_rate, 7.5);
  EXPECT_EQ(back.run.navigator.lidar.relocalisation.max_gap, 0.9);
  EXPECT_FALSE(contains(to_yaml(run), "\nregistration:"));
  registration::PipelineConfig reg;
  reg.voxel_size = 0.3;
  EXPECT_EQ(parse_config(to_yaml(reg), "reg.yaml").registration.voxel_size, 0.3);
  FeaturesConfig f;
  f.iss.gamma_21 = 0.5;
  EXPECT_EQ(parse_config(to_yaml(f), "f.yaml").features.iss.gamma_21, 0.5);
}

TEST(ConfigYaml, ReadsFiles) {
  const auto path = std::filesystem::temp_directory_path() / "fednav_config_yaml_test.yaml";
  {
    std::ofstream file(path);
    file << "run:\n  output_rate: 5\nnavigator:\n  filter:\n    main:\n      wls_window: 4\n"
            "registration:\n  voxel_size: 0.2\nfeatures:\n  voxel_sift:\n    voxel_size: 0.4\n";
  }
  const RunConfig run = read_run_config(path.string());
  EXPECT_EQ(run.output_rate, 5.0);
  EXPECT_EQ(run.navigator.filter.main.wls_window, 4);
  EXPECT_EQ(read_registration_config(path.string()).voxel_size, 0.2);
  EXPECT_EQ(read_features_config(path.string()).voxel_sift.voxel_size, 0.4);
  std::filesystem::remove(path);
}

// `fednav config` prints a file that read_run_config takes (the program is built beside the tests).
TEST(ConfigYaml, FednavConfigOutputParses) {
  const std::filesystem::path program = std::filesystem::path(FEDNAV_BINARY_DIR) / "fednav";
  if (!std::filesystem::exists(program)) GTEST_SKIP() << program << " not built";
  const auto out = std::filesystem::temp_directory_path() / "fednav_config_cli_test.yaml";
  const std::string command = program.string() + " config > " + out.string();
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream file(out);
  std::stringstream text;
  text << file.rdbuf();
  EXPECT_EQ(text.str(), to_yaml(ConfigFile{}));
  EXPECT_EQ(to_yaml(read_run_config(out.string())), to_yaml(RunConfig{}));
  std::filesystem::remove(out);
}

}  // namespace
}  // namespace fednav::pipeline
