#include "progress.h"

#include <unistd.h>

#include <cstdio>

namespace rvx::cmd {

ProgressBar::ProgressBar() : enabled_(isatty(STDERR_FILENO) == 1) {
  control_.progress = [this](double f, const std::string& stage) { draw(f, stage); };
}

ProgressBar::~ProgressBar() {
  if (drawn_) std::fputs("\n", stderr);
}

void ProgressBar::draw(double fraction, const std::string& stage) {
  const int percent = int(fraction * 100.0 + 0.5);
  if (percent == last_percent_ && stage == last_stage_) return;  // redraw only on change
  last_percent_ = percent;
  last_stage_ = stage;
  constexpr int kWidth = 40;
  const int filled = percent * kWidth / 100;
  std::string bar(std::size_t(filled), '#');
  bar.append(std::size_t(kWidth - filled), '.');
  std::fprintf(stderr, "\r[%s] %3d%% %-16s", bar.c_str(), percent, stage.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace rvx::cmd
