#pragma once
// libFuzzer targets of the toolkit's readers. A reader may refuse its input
// only with the toolkit's errors (stsp::Error: one line naming the place);
// any other exception escapes and libFuzzer reports it as a crash, as it does
// a signal, a leak or a sanitizer finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "stsp/core/error.hpp"

namespace stsp_fuzz {

inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

template <typename F>
int refuse_only_with_toolkit_errors(F&& read) {
  try {
    read();
  } catch (const stsp::Error&) {
  }
  return 0;
}

}  // namespace stsp_fuzz
