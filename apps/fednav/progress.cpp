#include "progress.hpp"

#include "command.hpp"

#include <iostream>
#include <memory>
#include <string>

namespace fednav::cli {

pipeline::StageProgress stage_progress() {
  if (!stderr_is_terminal()) return nullptr;
  struct State {
    std::string stage;
    int percent = -1;
  };
  auto state = std::make_shared<State>();
  return [state](const std::string& stage, double fraction) {
    const int percent = static_cast<int>(fraction * 100.0);
    if (stage == state->stage && percent == state->percent) return;
    if (stage != state->stage && !state->stage.empty() && state->percent < 100) std::cerr << "\n";
    state->stage = stage;
    state->percent = percent;
    const int filled = percent * 30 / 100;
    std::cerr << "\r  " << stage << " [" << std::string(static_cast<std::size_t>(filled), '#')
              << std::string(static_cast<std::size_t>(30 - filled), ' ') << "] " << percent << "%"
              << (percent >= 100 ? "\n" : "") << std::flush;
  };
}

}  // namespace fednav::cli
