#pragma once
// The settings of a run as a JSON object (the "config" entry of metrics.json), from the same field
// list as the YAML file (config_fields.hpp).

#include <fednav/pipeline/run.hpp>

#include <nlohmann/json.hpp>

namespace fednav::pipeline {

/// {"run": {...}, "navigator": {...}}: the keys and values of to_yaml(config).
[[nodiscard]] nlohmann::json config_json(const RunConfig& config);

}  // namespace fednav::pipeline
