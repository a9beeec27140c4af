#pragma once
// Owning handles for the SUNDIALS objects the simulator (CVODE, ARKODE ARKStep, IDA) and statics (KINSOL) use, and the one return-code check.
//
// Declare a Context before every object created in it: members are destroyed in reverse order, so the
// solver memory, linear solver, matrix and vectors are freed before their context.

#include <arkode/arkode_arkstep.h>
#include <cvode/cvode.h>
#include <ida/ida.h>
#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace softloop::sim::sundials {

// Throws std::runtime_error naming the call when a SUNDIALS return code is negative (an error).
inline void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("SUNDIALS ") + what + " failed: flag " + std::to_string(flag));
}

// Throws std::runtime_error naming the call when a SUNDIALS constructor returned null.
template <typename T>
T check_created(T object, const char* what) {
  if (!object) throw std::runtime_error(std::string("SUNDIALS ") + what + " failed");
  return object;
}

// The text of a *GetReturnFlagName result (malloc'ed by SUNDIALS), freed here; `fallback` when null.
inline std::string take_flag_name(char* name, const char* fallback) {
  std::string text = name ? name : fallback;
  std::free(name);
  return text;
}

class Context {
 public:
  Context() { check(SUNContext_Create(nullptr, &ctx_), "SUNContext_Create"); }
  ~Context() { SUNContext_Free(&ctx_); }
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  operator SUNContext() const { return ctx_; }

 private:
  SUNContext ctx_ = nullptr;
};

struct VectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix A) const { SUNMatDestroy(A); }
};
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver ls) const { SUNLinSolFree(ls); }
};
struct CVodeDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};
struct ARKStepDeleter {
  void operator()(void* mem) const { ARKStepFree(&mem); }
};
struct IDADeleter {
  void operator()(void* mem) const { IDAFree(&mem); }
};
struct KinsolDeleter {
  void operator()(void* mem) const { KINFree(&mem); }
};

using Vector = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;
using Matrix = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using LinearSolver = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter>;
using CVodeMem = std::unique_ptr<void, CVodeDeleter>;
using ARKStepMem = std::unique_ptr<void, ARKStepDeleter>;
using IDAMem = std::unique_ptr<void, IDADeleter>;
using KinsolMem = std::unique_ptr<void, KinsolDeleter>;

// A serial vector of `size` entries; throws if it cannot be created.
inline Vector serial_vector(sunindextype size, SUNContext ctx) {
  return Vector(check_created(N_VNew_Serial(size, ctx), "N_VNew_Serial"));
}

}  // namespace softloop::sim::sundials
