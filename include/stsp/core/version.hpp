#pragma once
// The toolkit's version, and the versions of the numerical libraries it was
// built with (for `stsp --version` and the metadata of every JSON output).
#include <string>

namespace stsp {

std::string version();           // e.g. "0.2.0"
std::string library_versions();  // one line per library: "SUNDIALS 6.4.1", ...

}  // namespace stsp
