// Long: the default error control against the strict one on every preset's
// 1000 s spectrum (C1 alone is in the default suite).
#include <gtest/gtest.h>

#include "lyapunov_paths.hpp"
#include "stsp/model/factory.hpp"
#include "stsp/model/presets.hpp"

TEST(LyapunovLong, DefaultErrorControlKeepsEveryPresetSpectrumOfTheStrictPath) {
  for (const auto& preset : stsp::load_presets()) {
    SCOPED_TRACE(preset.name);
    stsp_test::expect_default_error_control_keeps_spectrum(*stsp::make_model("stsp", preset.apply()),
                                                           1e-4, 1e-5);
  }
}
