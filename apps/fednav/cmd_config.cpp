// fednav config: prints every setting with its default as one YAML file, the file that --config
// takes (docs/design.md, "Configuration").
#include "command.hpp"

#include <fednav/pipeline/config_yaml.hpp>

#include <iostream>
#include <memory>
#include <string>

namespace fednav::cli {
namespace {

struct ConfigOptions {
  std::string config;
};

int run_config(const ConfigOptions& o) {
  const pipeline::ConfigFile config = o.config.empty() ? pipeline::ConfigFile{} : pipeline::read_config(o.config);
  std::cout << pipeline::to_yaml(config);
  return 0;
}

}  // namespace

void add_config_command(CLI::App& app) {
  auto options = std::make_shared<ConfigOptions>();
  add_command(
      app, "config",
      "Print every setting of every module as one YAML file, with the defaults: sections run and navigator\n"
      "(fednav run, fednav demo), registration (fednav register), features (fednav features). Edit it and\n"
      "pass it with --config FILE; keys left out keep their defaults, unknown keys are errors.",
      [options](CLI::App& sub) {
        sub.add_option("--config", options->config, "check this file and print it completed with the defaults");
      },
      [options]() { return run_config(*options); });
}

}  // namespace fednav::cli
