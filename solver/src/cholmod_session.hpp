#pragma once
// RAII for CHOLMOD's workspace (cholmod_common, 64-bit index interface, the
// one SuiteSparseQR uses too), silent: callers read the status themselves.

#include <cholmod.h>

#include <algorithm>
#include <cstddef>
#include <vector>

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

// A compressed-column copy of the triplets (rows[k], cols[k], values[k]) of
// a rows x cols matrix; duplicates are summed. stype: 0 unsymmetric, 1 the
// upper triangle of a symmetric matrix. The caller frees it.
inline cholmod_sparse* sparse_from_triplets(std::size_t rows, std::size_t cols,
                                            const std::vector<SuiteSparse_long>& row_index,
                                            const std::vector<SuiteSparse_long>& col_index,
                                            const std::vector<double>& values, int stype, cholmod_common* cc) {
  cholmod_triplet* t =
      cholmod_l_allocate_triplet(rows, cols, std::max<std::size_t>(1, values.size()), stype, CHOLMOD_REAL, cc);
  std::copy(row_index.begin(), row_index.end(), static_cast<SuiteSparse_long*>(t->i));
  std::copy(col_index.begin(), col_index.end(), static_cast<SuiteSparse_long*>(t->j));
  std::copy(values.begin(), values.end(), static_cast<double*>(t->x));
  t->nnz = values.size();
  cholmod_sparse* a = cholmod_l_triplet_to_sparse(t, values.size(), cc);
  cholmod_l_free_triplet(&t, cc);
  return a;
}

}  // namespace cellstress::solver
