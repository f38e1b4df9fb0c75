#pragma once
// A one-line progress bar on stderr for long loads, drawn only when stderr is a terminal so
// scripts and tests see clean output.
#include <string>

#include "io/load_control.h"

namespace rvx::cmd {

class ProgressBar {
 public:
  ProgressBar();
  ~ProgressBar();  // ends the line if anything was drawn
  // Null when stderr is not a terminal.
  const LoadControl* control() const { return enabled_ ? &control_ : nullptr; }

 private:
  void draw(double fraction, const std::string& stage);
  LoadControl control_;
  bool enabled_ = false, drawn_ = false;
  int last_percent_ = -1;
  std::string last_stage_;
};

}  // namespace rvx::cmd
