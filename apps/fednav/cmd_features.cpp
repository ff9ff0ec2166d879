// fednav features: keypoints of one cloud by Voxel-SIFT (the paper's detector and descriptor) or ISS
// (docs/design.md).
#include "command.hpp"

#include <fednav/cloud/point_cloud.hpp>
#include <fednav/core/error.hpp>
#include <fednav/features/iss.hpp>
#include <fednav/features/voxel_sift.hpp>
#include <fednav/io/cloud_io.hpp>
#include <fednav/pipeline/config_yaml.hpp>

#include <fmt/format.h>

#include <chrono>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

namespace fednav::cli {
namespace {

struct FeaturesOptions {
  std::string input;
  std::string config;
  std::string method;  // empty: the file's, else voxel-sift
  std::string out;
  double voxel = 0.0;  // > 0: overrides the file
  std::optional<double> salient_radius;
  std::optional<double> non_max_radius;
  bool json = false;
};

// The file's settings (or the defaults) with the command-line options over them.
pipeline::FeaturesConfig features_config(const FeaturesOptions& o) {
  pipeline::FeaturesConfig c = o.config.empty() ? pipeline::FeaturesConfig{} : pipeline::read_features_config(o.config);
  if (!o.method.empty()) c.method = o.method;
  if (c.method != "voxel-sift" && c.method != "iss") {
    throw Error("--method: expected voxel-sift or iss, got '" + c.method + "'");
  }
  if (o.voxel > 0.0) c.voxel_sift.voxel_size = o.voxel;
  if (o.salient_radius) c.iss.salient_radius = *o.salient_radius;
  if (o.non_max_radius) c.iss.non_max_radius = *o.non_max_radius;
  return c;
}

int run_features(const FeaturesOptions& o) {
  const pipeline::FeaturesConfig config = features_config(o);
  const io::CloudReadResult in = io::read_cloud_file(o.input);

  const auto start = std::chrono::steady_clock::now();
  const features::Keypoints k = config.method == "iss" ? features::detect_iss(in.cloud, config.iss)
                                                       : features::detect_voxel_sift(in.cloud, config.voxel_sift);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (!o.out.empty()) io::write_cloud(o.out, cloud::select(in.cloud, k.source_index));
  std::string text = fmt::format(
      "fednav features: {} ({} points{}), method {}: {} keypoints{} in {:.2f} ms\n", o.input, in.cloud.size(),
      in.dropped_non_finite > 0 ? fmt::format(", {} non-finite dropped", in.dropped_non_finite) : "", config.method,
      k.size(), k.descriptors.cols() > 0 ? fmt::format(" with {}-D descriptors", k.descriptors.cols()) : "",
      seconds * 1e3);
  if (!o.out.empty()) text += "  keypoints written to " + o.out + "\n";
  if (!o.json) {
    std::cout << text;
    return 0;
  }
  std::cerr << text;
  print_json({{"points", in.cloud.size()},
              {"keypoints", k.size()},
              {"seconds", seconds},
              {"method", config.method},
              {"dropped_non_finite", in.dropped_non_finite},
              {"descriptor_size", k.descriptors.cols()}});
  return 0;
}

}  // namespace

void add_features_command(CLI::App& app) {
  auto options = std::make_shared<FeaturesOptions>();
  add_command(
      app, "features",
      "Keypoints of one cloud (PCD, PLY, KITTI .bin or fednav .bin): voxel-sift is the paper's detector with\n"
      "its descriptor; iss is Intrinsic Shape Signatures (Zhong 2009). --out writes the keypoints as a cloud\n"
      "(PCD as DATA binary, or PLY, by extension). The time excludes file I/O.",
      [options](CLI::App& sub) {
        sub.add_option("--input", options->input, "input cloud")->required();
        sub.add_option("--method", options->method, "voxel-sift (default) | iss");
        sub.add_option("--config", options->config,
                       "settings file (section features; fednav config prints the defaults); the options\n"
                       "below override it");
        sub.add_option("--out", options->out, "write the keypoints to this cloud file (.pcd, .ply or .bin)");
        sub.add_option("--voxel", options->voxel, "voxel-sift: voxel edge in m (default 0.25, for 16-line scans)");
        sub.add_option("--salient-radius", options->salient_radius, "iss: salient radius in m (default 6x resolution)");
        sub.add_option("--non-max-radius", options->non_max_radius,
                       "iss: non-maximum radius in m (default 4x resolution)");
        sub.add_flag("--json", options->json, "print one JSON object on stdout");
      },
      [options]() { return run_features(*options); });
}

}  // namespace fednav::cli
