#pragma once
// A one-line progress display on stderr for runs that take long: the label
// and a percentage, rewritten in place and erased when done.
#include <functional>
#include <string>

namespace stsp {

class ProgressLine {
 public:
  // Disabled: every call does nothing.
  ProgressLine(bool enabled, std::string label) : enabled_(enabled), label_(std::move(label)) {}
  ~ProgressLine() { done(); }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  // Shows `fraction` (0..1) as a whole percentage; writes only when it changed.
  void update(double fraction);
  // update() as a callback for the library's progress hooks; valid while this lives.
  std::function<void(double)> callback() {
    return [this](double f) { update(f); };
  }
  // Erases the line if it was shown.
  void done();

 private:
  bool enabled_, shown_ = false;
  std::string label_;
  int last_percent_ = -1;
};

}  // namespace stsp
