#include "stsp/core/version.hpp"

#ifndef STSP_VERSION
#error "STSP_VERSION must be defined by the build"
#endif

namespace stsp {

std::string_view toolkit_version() { return STSP_VERSION; }

}  // namespace stsp
