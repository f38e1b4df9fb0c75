#pragma once
// Progress reporting and cancellation for long loads (a DICOM series of hundreds of files).
// Plain data so the command line and the application can both drive it.
#include <atomic>
#include <functional>
#include <string>

namespace rvx {

struct LoadControl {
  // Called on the loading thread with a fraction in 0..1 and what is being done ("scanning",
  // "reading slices"). Keep it cheap: it runs once per file.
  std::function<void(double fraction, const std::string& stage)> progress;
  // Set to true from any thread to stop the load; the loader returns an error "... cancelled".
  const std::atomic<bool>* cancel = nullptr;

  bool cancelled() const { return cancel && cancel->load(std::memory_order_relaxed); }
  void report(double fraction, const std::string& stage) const {
    if (progress) progress(fraction, stage);
  }
};

}  // namespace rvx
