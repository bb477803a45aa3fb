#pragma once
#include <string_view>

namespace stsp {

// The toolkit's version (the project version of CMakeLists.txt), recorded in
// files whose contents depend on the code that wrote them.
std::string_view toolkit_version();

}  // namespace stsp
