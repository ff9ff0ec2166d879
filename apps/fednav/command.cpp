#include "command.hpp"

#include <fednav/core/error.hpp>

#include <unistd.h>

#include <iostream>
#include <memory>

namespace fednav::cli {

void add_command(CLI::App& app, const std::string& name, const std::string& description,
                 const std::function<void(CLI::App&)>& add_options, std::function<int()> run) {
  CLI::App* sub = app.add_subcommand(name, description);
  add_options(*sub);
  sub->callback([name, run = std::move(run)]() {
    int code = 0;
    try {
      code = run();
    } catch (const std::exception& e) {
      std::cerr << "fednav " << name << ": " << e.what() << "\n";
      code = 1;
    }
    if (code != 0) throw CLI::RuntimeError(code);
  });
}

void print_json(const nlohmann::json& object) { std::cout << object.dump(2) << std::endl; }

bool stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

}  // namespace fednav::cli
