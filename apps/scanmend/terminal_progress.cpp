#include "terminal_progress.h"

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

namespace scanmend::cli {

ProgressCallback make_terminal_progress() {
  struct State {
    std::string stage;
    std::chrono::steady_clock::time_point last{};
    bool open = false;  // a bar for `stage` is drawn and not finished
  };
  auto state = std::make_shared<State>();
  return [state](std::string_view stage, double fraction) {
    const auto now = std::chrono::steady_clock::now();
    const bool done = fraction >= 1.0;
    const bool new_stage = stage != state->stage;
    if (!new_stage && !state->open) return;  // this stage already finished
    if (!done && !new_stage && now - state->last < std::chrono::milliseconds(100)) return;
    if (new_stage && state->open) std::fputc('\n', stderr);
    state->stage = stage;
    state->last = now;
    constexpr int kWidth = 30;
    const int filled = int(fraction * kWidth + 0.5);
    std::fprintf(stderr, "\r%-12.*s [%.*s%*s] %3d%%", int(stage.size()), stage.data(), filled,
                 "##############################", kWidth - filled, "", int(fraction * 100 + 0.5));
    state->open = !done;
    if (done) std::fputc('\n', stderr);
    std::fflush(stderr);
  };
}

}  // namespace scanmend::cli
