#pragma once
// The pieces every subcommand shares: registration with the top-level app, JSON output and the
// one-line error contract of docs/design.md.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <functional>
#include <string>

namespace fednav::cli {

/// Registers a subcommand. `run` returns the process exit code; a thrown fednav::Error (or any
/// std::exception) becomes "fednav <name>: <message>" on stderr and exit code 1.
void add_command(CLI::App& app, const std::string& name, const std::string& description,
                 const std::function<void(CLI::App&)>& add_options, std::function<int()> run);

/// Prints exactly one JSON object on stdout (the --json contract).
void print_json(const nlohmann::json& object);

/// True when stderr is a terminal (progress bars only then).
[[nodiscard]] bool stderr_is_terminal();

// One function per subcommand, each in its own cmd_<name>.cpp.
void add_eval_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_register_command(CLI::App& app);
void add_features_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_demo_command(CLI::App& app);
void add_config_command(CLI::App& app);

}  // namespace fednav::cli
