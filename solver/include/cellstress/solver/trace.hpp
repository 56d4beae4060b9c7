#pragma once
// The trace of a compression run: a CSV file with one row every `interval`
// steps and one at the stop, holding what shows the protocol at work and
// how quasi-static it stays (phase, phi, stresses, Ek, Ek / elastic, strain
// rate, inertial number, contacts). Columns and units: docs/solver.md,
// "Trace". Format version 1: readers look columns up by name; a later
// version may add columns at the end, never rename or remove one.
//
// TraceFile(path, interval, from_step): from_step 0 starts a new file (its
// header); a resumed run passes the step of its checkpoint, and the file is
// cut back to its rows up to that step (rewritten atomically; a stop row at
// that step, of a run stopped by --max-steps, goes too), so that the
// resumed run's trace is the uninterrupted run's, byte for byte. A missing
// file is started anew. Rows are flushed as they are written: a killed run
// keeps them up to the kill, and its resume drops those after the
// checkpoint before writing them again.
// record(run): writes a row if the run's step is a multiple of the
// interval or the run is done.
//
// Errors: io::InputError naming the file (and line) when a trace to resume
// is not one (another header, a row without a step); std::runtime_error
// when the file cannot be written.

#include <fstream>
#include <string>
#include <vector>

#include "cellstress/solver/compression.hpp"

namespace cellstress::solver {

std::vector<std::string> trace_columns();

class TraceFile {
 public:
  TraceFile(std::string path, long interval, long from_step);
  void record(const Compression& run);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  long interval_;
  long last_step_ = -1;
  std::ofstream out_;
};

}  // namespace cellstress::solver
