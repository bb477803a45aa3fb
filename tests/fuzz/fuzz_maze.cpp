// The maze map reader (--environment maze --map).
#include "fuzz_support.hpp"
#include "stsp/robot/environment.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return stsp_fuzz::refuse_only_with_toolkit_errors(
      [&] { (void)stsp::robot::parse_maze(stsp_fuzz::text_of(data, size), "fuzz.txt", 1.0); });
}
