#pragma once
// A progress bar for the named stages of a long command, on stderr and only when stderr is a
// terminal (docs/design.md, "Command line").

#include <fednav/pipeline/run.hpp>

namespace fednav::cli {

/// Draws "stage [####    ] 40%" on stderr for a terminal; nothing (nullptr) otherwise.
[[nodiscard]] pipeline::StageProgress stage_progress();

}  // namespace fednav::cli
