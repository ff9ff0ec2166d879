#pragma once
/// @file
/// One YAML file for every setting of the program (docs/design.md, "Configuration"). Its sections:
///
///     run:           the methods and rates of `fednav run` / `fednav demo` (RunConfig's own fields)
///     navigator:     RunConfig::navigator — filter, LiDAR odometry, direct VO, visual front end
///     registration:  `fednav register` (registration::PipelineConfig)
///     features:      `fednav features` (FeaturesConfig)
///
/// Every section and key is optional: what the file leaves out keeps the default of its struct.
/// Reading is strict: an unknown section or key, a value of the wrong type and a value out of its
/// range are errors (fednav::FileError) naming the file, the key's full path (e.g.
/// `navigator.lidar.map.voxel_size`) and the value. Enums are written by name ("hybrid",
/// "point-to-plane"). The fields are listed once (src/pipeline/config_fields.hpp) for reading,
/// writing and the record in metrics.json.

#include <fednav/features/iss.hpp>
#include <fednav/features/voxel_sift.hpp>
#include <fednav/pipeline/run.hpp>
#include <fednav/registration/pipeline.hpp>

#include <string>

namespace fednav::pipeline {

/// Settings of `fednav features`.
struct FeaturesConfig {
  /// "voxel-sift" (the paper's detector and descriptor) or "iss".
  std::string method = "voxel-sift";
  features::VoxelSiftConfig voxel_sift;  ///< the Voxel-SIFT detector and descriptor
  features::IssConfig iss;               ///< the ISS detector
};

/// Every section of a configuration file.
struct ConfigFile {
  RunConfig run;                              ///< sections `run` and `navigator`
  registration::PipelineConfig registration;  ///< section `registration`
  FeaturesConfig features;                    ///< section `features`
};

/// Reads a configuration file over the defaults. Throws FileError (file unreadable, not YAML,
/// unknown section or key, wrong type, value out of range), naming the file and the key path.
[[nodiscard]] ConfigFile read_config(const std::string& path);
/// The same from YAML text; `source` names it in error messages.
[[nodiscard]] ConfigFile parse_config(const std::string& text, const std::string& source);

/// The `run` and `navigator` sections of a file (the others are checked as well, not returned).
[[nodiscard]] RunConfig read_run_config(const std::string& path);
/// The `registration` section of a file (the others are checked as well).
[[nodiscard]] registration::PipelineConfig read_registration_config(const std::string& path);
/// The `features` section of a file (the others are checked as well).
[[nodiscard]] FeaturesConfig read_features_config(const std::string& path);

/// Every setting as a complete configuration file, with a comment on each field's range or
/// choices; read_config gives the same values back.
[[nodiscard]] std::string to_yaml(const ConfigFile& config);
/// The `run` and `navigator` sections alone (what `fednav run` writes to OUT/config.yaml).
[[nodiscard]] std::string to_yaml(const RunConfig& config);
/// The `registration` section alone.
[[nodiscard]] std::string to_yaml(const registration::PipelineConfig& config);
/// The `features` section alone.
[[nodiscard]] std::string to_yaml(const FeaturesConfig& config);

}  // namespace fednav::pipeline
