#include "stsp/core/data.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <system_error>

#ifndef STSP_SOURCE_DATA_DIR
#error "STSP_SOURCE_DATA_DIR must be defined by the build"
#endif
#ifndef STSP_BUILD_LIBRARY_DIR
#error "STSP_BUILD_LIBRARY_DIR must be defined by the build"
#endif
#ifndef STSP_LIBRARY_TO_DATA
#error "STSP_LIBRARY_TO_DATA must be defined by the build"
#endif

namespace stsp {

namespace {

namespace fs = std::filesystem;

// The folder of the file this function was loaded from: libstsp.so, or the
// executable a static copy was linked into.
fs::path loaded_from() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&loaded_from), &info) == 0 || !info.dli_fname) return {};
  std::error_code ec;
  const fs::path file = fs::weakly_canonical(fs::path(info.dli_fname), ec);
  return ec ? fs::path() : file.parent_path();
}

bool same_folder(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return !a.empty() && fs::equivalent(a, b, ec) && !ec;
}

}  // namespace

fs::path data_directory() {
  if (const char* dir = std::getenv("STSP_DATA_DIR"); dir && *dir) return dir;
  const fs::path here = loaded_from();
  if (here.empty() || same_folder(here, STSP_BUILD_LIBRARY_DIR)) return STSP_SOURCE_DATA_DIR;
  return (here / STSP_LIBRARY_TO_DATA).lexically_normal();
}

fs::path data_file(const std::string& name) { return data_directory() / name; }

}  // namespace stsp
