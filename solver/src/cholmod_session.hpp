#pragma once
// RAII for CHOLMOD's workspace (cholmod_common, 64-bit index interface, the
// one SuiteSparseQR uses too), silent: callers read the status themselves.

#include <cholmod.h>

namespace cellstress::solver {

class CholmodSession {
 public:
  CholmodSession() {
    cholmod_l_start(&common_);
    common_.print = 0;
  }
  ~CholmodSession() { cholmod_l_finish(&common_); }
  CholmodSession(const CholmodSession&) = delete;
  CholmodSession& operator=(const CholmodSession&) = delete;
  cholmod_common* get() { return &common_; }

 private:
  cholmod_common common_;
};

}  // namespace cellstress::solver
