#include "stsp/io/progress.hpp"

#include <fmt/format.h>

#include <iostream>

namespace stsp {

void ProgressLine::update(double fraction) {
  if (!enabled_) return;
  const int percent = static_cast<int>(100.0 * fraction);
  if (percent == last_percent_) return;
  last_percent_ = percent;
  shown_ = true;
  std::cerr << fmt::format("\r{}: {:3d}%", label_, percent) << std::flush;
}

void ProgressLine::done() {
  if (shown_) std::cerr << "\r\033[K" << std::flush;
  shown_ = false;
}

}  // namespace stsp
