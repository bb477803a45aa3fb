#include "sundials.hpp"

#include <cstdlib>
#include <fmt/format.h>

#include "stsp/core/error.hpp"

namespace stsp::sundials {

Context::Context() {
  if (SUNContext_Create(nullptr, &ctx_) != 0 || !ctx_)
    throw NumericalError("SUNDIALS: SUNContext_Create failed");
}

Context::~Context() { SUNContext_Free(&ctx_); }

NVector make_vector(sunindextype n, const Context& ctx) {
  NVector v(N_VNew_Serial(n, ctx.get()));
  if (!v) throw NumericalError(fmt::format("SUNDIALS: cannot allocate a vector of length {}", n));
  return v;
}

NVectorArray::NVectorArray(int count, sunindextype n, const Context& ctx) : count_(count) {
  if (count <= 0) return;
  NVector proto = make_vector(n, ctx);
  v_ = N_VCloneVectorArray(count, proto.get());
  if (!v_) throw NumericalError(fmt::format("SUNDIALS: cannot allocate {} vectors", count));
}

NVectorArray::~NVectorArray() {
  if (v_) N_VDestroyVectorArray(v_, count_);
}

std::string flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);  // malloc'ed by SUNDIALS
  std::string s = name ? name : fmt::format("flag {}", flag);
  std::free(name);
  return s;
}

}  // namespace stsp::sundials
