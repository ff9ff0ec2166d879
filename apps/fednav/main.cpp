// fednav: indoor positioning by federated filtering of IMU, LiDAR and monocular camera.
#include "command.hpp"

#include <fednav/core/heap.hpp>

#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  fednav::keep_freed_heap_mapped();
  CLI::App app{
      "fednav: indoor robot positioning that fuses a strapdown INS, LiDAR odometry and monocular\n"
      "visual odometry with a federated Kalman filter. Every subcommand has --help; with --json it\n"
      "prints one JSON object on stdout. Errors: one line on stderr, non-zero exit."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "fednav 0.1.0");
  fednav::cli::add_eval_command(app);
  fednav::cli::add_simulate_command(app);
  fednav::cli::add_register_command(app);
  fednav::cli::add_features_command(app);
  fednav::cli::add_run_command(app);
  fednav::cli::add_demo_command(app);
  fednav::cli::add_config_command(app);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
