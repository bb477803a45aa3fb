#pragma once
// RAII owners for the SUNDIALS C handles used by the toolkit. The toolkit
// links CVODES only (a superset of CVODE with the same symbols), so plain
// integration and forward sensitivities share one library.
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <memory>
#include <string>

namespace stsp::sundials {

class Context {
 public:
  Context();
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  SUNContext get() const { return ctx_; }

 private:
  SUNContext ctx_ = nullptr;
};

struct NVectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
using NVector = std::unique_ptr<std::remove_pointer_t<N_Vector>, NVectorDeleter>;
NVector make_vector(sunindextype n, const Context& ctx);

// An array of Ns serial vectors (sensitivities).
class NVectorArray {
 public:
  NVectorArray(int count, sunindextype n, const Context& ctx);
  ~NVectorArray();
  NVectorArray(const NVectorArray&) = delete;
  NVectorArray& operator=(const NVectorArray&) = delete;
  N_Vector* get() const { return v_; }
  N_Vector operator[](int i) const { return v_[i]; }
  int size() const { return count_; }

 private:
  N_Vector* v_ = nullptr;
  int count_ = 0;
};

struct MatrixDeleter {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
using Matrix = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;

struct LinearSolverDeleter {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
using LinearSolver = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter>;

struct CvodeMemDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};
using CvodeMemory = std::unique_ptr<void, CvodeMemDeleter>;

// The symbolic name of a CVODE return flag, e.g. "CV_TOO_MUCH_WORK".
std::string flag_name(int flag);

}  // namespace stsp::sundials
