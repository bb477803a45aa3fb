// The scan row file reader (--resume, --merge): header, column line, rows.
#include "fuzz_support.hpp"
#include "stsp/scan/engine.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return stsp_fuzz::refuse_only_with_toolkit_errors(
      [&] { (void)stsp::check_scan_file(stsp_fuzz::text_of(data, size), "fuzz.csv"); });
}
