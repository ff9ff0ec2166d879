// fednav register: the transform T_target_source between two clouds (docs/design.md), by
// the paper's Voxel-SIFT + RANSAC + ICP pipeline or by plain ICP from an initial guess.
#include "command.hpp"

#include <fednav/core/error.hpp>
#include <fednav/io/cloud_io.hpp>
#include <fednav/pipeline/config_yaml.hpp>
#include <fednav/registration/pipeline.hpp>

#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace fednav::cli {
namespace {

struct RegisterOptions {
  std::string source;
  std::string target;
  std::string config;
  std::string method;  // empty: the file's, else voxel-sift
  std::string init;
  double voxel = 0.1;
  CLI::Option* voxel_option = nullptr;  // given on the command line: overrides the file
  bool json = false;
};

// "16 numbers" (row-major 4x4) or "x,y,z,yaw" (m, m, m, degrees); commas or spaces between.
SE3 parse_initial_guess(const std::string& text) {
  std::string spaced = text;
  for (char& c : spaced) {
    if (c == ',' || c == ';') c = ' ';
  }
  std::istringstream in(spaced);
  std::vector<double> v;
  std::string token;
  while (in >> token) {
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(token, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != token.size() || !std::isfinite(x)) throw Error("--init: '" + token + "' is not a finite number");
    v.push_back(x);
  }
  if (v.size() == 4) return SE3(SO3::rot_z(v[3] * M_PI / 180.0), {v[0], v[1], v[2]});
  if (v.size() == 16) {
    Eigen::Matrix4d T;
    for (int i = 0; i < 16; ++i) T(i / 4, i % 4) = v[static_cast<std::size_t>(i)];
    if (!T.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), 1e-9)) throw Error("--init: the last row must be 0 0 0 1");
    const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
    if (!(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-4) || R.determinant() < 0.0) {
      throw Error("--init: the upper-left 3x3 block is not a rotation");
    }
    return SE3(T);
  }
  throw Error("--init: expected 16 numbers (row-major 4x4) or x,y,z,yaw_deg, got " + std::to_string(v.size()) +
              " numbers");
}

// The settings file's registration section (or the defaults), with the command line's overrides.
registration::PipelineConfig register_config(const RegisterOptions& o) {
  registration::PipelineConfig config =
      o.config.empty() ? registration::PipelineConfig{} : pipeline::read_registration_config(o.config);
  if (!o.method.empty()) config.method = registration::parse_method(o.method);
  if (o.voxel_option->count() > 0) config.voxel_size = o.voxel;
  return config;
}

// The human-readable report: clouds, outcome, transform, stage times, degeneracy.
std::string register_text(const RegisterOptions& o, std::size_t source_points, std::size_t target_points,
                          const registration::PipelineConfig& config, const registration::RegistrationResult& r) {
  const Eigen::Matrix4d T = r.T_target_source.matrix();
  const auto& t = r.timings;
  std::string text = fmt::format(
      "fednav register: {} -> {} ({} / {} points, method {}, voxel {} m)\n"
      "  {}: fitness {:.4f}, rmse {:.4f} m, {} inliers, {} iterations\n"
      "  T_target_source =\n",
      o.source, o.target, source_points, target_points, registration::to_string(config.method), config.voxel_size,
      r.converged ? "converged" : "FAILED (" + r.failure_reason + ")", r.fitness, r.rmse, r.num_inliers, r.iterations);
  for (int i = 0; i < 4; ++i) {
    text += fmt::format("    {:12.6f} {:12.6f} {:12.6f} {:12.6f}\n", T(i, 0), T(i, 1), T(i, 2), T(i, 3));
  }
  text += fmt::format(
      "  time {:.1f} ms: downsample {:.1f}, target tree+normals {:.1f}, features {:.1f}, matching {:.1f}, "
      "RANSAC {:.1f}, keypoint ICP {:.1f}, ICP {:.1f}\n"
      "  degeneracy: translation eigenvalues {:.3g} {:.3g} {:.3g}, rotation condition {:.3g}\n",
      t.total * 1e3, t.downsample * 1e3, t.prepare * 1e3, t.features * 1e3, t.matching * 1e3, t.ransac * 1e3,
      t.keypoint_icp * 1e3, t.fine_icp * 1e3, r.degeneracy.translation_eigenvalues(0),
      r.degeneracy.translation_eigenvalues(1), r.degeneracy.translation_eigenvalues(2),
      r.degeneracy.rotation_condition);
  return text;
}

// A finite number, or null (JSON has no infinity).
nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

// The --json object (docs/design.md, the CLI contract).
nlohmann::json register_json(const registration::PipelineConfig& config, const registration::RegistrationResult& r) {
  const Eigen::Matrix4d T = r.T_target_source.matrix();
  std::vector<double> transform(16);
  for (int i = 0; i < 16; ++i) transform[static_cast<std::size_t>(i)] = T(i / 4, i % 4);
  const auto& t = r.timings;
  const Eigen::Vector3d& e = r.degeneracy.translation_eigenvalues;
  return {{"transform", transform},
          {"seconds", t.total},
          {"fitness", r.fitness},
          {"rmse", r.rmse},
          {"converged", r.converged},
          {"iterations", r.iterations},
          {"inliers", r.num_inliers},
          {"method", registration::to_string(config.method)},
          {"failure", registration::to_string(r.failure)},
          {"failure_reason", r.failure_reason},
          {"stages",
           {{"downsample", t.downsample},
            {"prepare", t.prepare},
            {"features", t.features},
            {"matching", t.matching},
            {"ransac", t.ransac},
            {"keypoint_icp", t.keypoint_icp},
            {"fine_icp", t.fine_icp}}},
          {"degeneracy",
           {{"translation_eigenvalues", {e(0), e(1), e(2)}},
            {"translation_condition", finite_or_null(r.degeneracy.translation_condition)},
            {"rotation_condition", finite_or_null(r.degeneracy.rotation_condition)}}}};
}

int run_register(const RegisterOptions& o) {
  const registration::PipelineConfig config = register_config(o);
  const SE3 guess = o.init.empty() ? SE3() : parse_initial_guess(o.init);
  if (config.method == registration::Method::voxel_sift && !o.init.empty()) {
    std::cerr << "fednav register: note: voxel-sift is a global method, --init is not used\n";
  }
  const cloud::PointCloud source = io::read_cloud(o.source);
  const cloud::PointCloud target = io::read_cloud(o.target);
  const registration::RegistrationResult r = registration::register_clouds(source, target, config, guess);
  const std::string text = register_text(o, source.size(), target.size(), config, r);
  if (!o.json) {
    std::cout << text;
    return 0;
  }
  std::cerr << text;
  print_json(register_json(config, r));
  return 0;
}

}  // namespace

void add_register_command(CLI::App& app) {
  auto options = std::make_shared<RegisterOptions>();
  add_command(
      app, "register",
      "Registers a source cloud to a target cloud: the transform T_target_source taking source points into\n"
      "the target frame. voxel-sift is the paper's pipeline (Voxel-SIFT keypoints, descriptor matching,\n"
      "RANSAC, ICP on the keypoints, point-to-plane ICP on the clouds), global: no guess needed. icp and\n"
      "icp-plane are plain point-to-point / point-to-plane ICP from --init (the paper's baseline).\n"
      "A registration that fails (too few points or keypoints, no overlap, degenerate geometry, no\n"
      "convergence) is reported with converged=false and the reason; the exit code is still 0.",
      [options](CLI::App& sub) {
        sub.add_option("--source", options->source, "source cloud (PCD, PLY, KITTI .bin or fednav .bin)")->required();
        sub.add_option("--target", options->target, "target cloud (same formats)")->required();
        sub.add_option("--method", options->method, "voxel-sift, icp or icp-plane")
            ->check(CLI::IsMember({"voxel-sift", "icp", "icp-plane"}))
            ->default_str("voxel-sift");
        sub.add_option("--config", options->config,
                       "settings file (section registration; fednav config prints the defaults);\n"
                       "--method and --voxel override it");
        sub.add_option("--init", options->init,
                       "initial guess of T_target_source for icp / icp-plane: \"16 numbers\" (row-major 4x4) or\n"
                       "x,y,z,yaw (metres, degrees); default identity");
        options->voxel_option =
            sub.add_option("--voxel", options->voxel, "voxel size of the downsampling of both clouds, m (0: none)")
                ->check(CLI::NonNegativeNumber)
                ->default_str("0.1");
        sub.add_flag("--json", options->json,
                     "print one JSON object on stdout: {transform (16 numbers, row-major), seconds (registration\n"
                     "time without file I/O), fitness, rmse, converged, ...}; human output goes to stderr");
      },
      [options]() { return run_register(*options); });
}

}  // namespace fednav::cli
