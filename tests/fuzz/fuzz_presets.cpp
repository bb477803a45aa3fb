// The preset table reader (presets.csv, --presets-file).
#include "fuzz_support.hpp"
#include "stsp/model/presets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return stsp_fuzz::refuse_only_with_toolkit_errors([&] {
    const auto presets = stsp::parse_presets(stsp_fuzz::text_of(data, size), "fuzz.csv");
    for (const auto& p : presets) (void)p.apply();
    (void)stsp::select_presets(presets, "all");
  });
}
