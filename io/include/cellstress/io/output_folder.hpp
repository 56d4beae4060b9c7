#pragma once
// An output folder that is replaced as one unit.
//
// OutputFolder(target): creates the staged folder .NAME.partial-PID beside
// target (NAME its last component, PID this process; same parent, so the
// same file system) and removes the staged folders of processes that no
// longer exist (runs killed by SIGKILL). The program writes every file of
// its output under path().
//
// commit(): carries over the entries of the earlier target that the new
// output does not have (a log, notes, the input packing; as hard links, so
// open files and locks stay valid), flushes the staged folder to disk and
// swaps it with the target in one step (renameat2 RENAME_EXCHANGE; a plain
// rename when there is no target yet), then removes the earlier output. A
// reader therefore sees at target either the complete earlier output or the
// complete new one, never a mix; entries the new output has replace the
// earlier ones whole (a sub-folder such as figures/ included).
//
// An OutputFolder destroyed before commit() (an error on the way) removes
// the staged folder and leaves target untouched; so does SIGINT, SIGTERM or
// SIGHUP (the signal then ends the program as usual). After a SIGKILL the
// staged folder stays until the next OutputFolder on the same target.
//
// On a file system without RENAME_EXCHANGE (NFS) the swap takes two
// renames: the earlier output steps aside to .NAME.replaced-PID, then the
// new one moves in. Between the two, target is absent (never mixed); a run
// that ends there leaves the earlier output aside, and the next
// OutputFolder on that target puts it back.
//
// Errors are std::runtime_error naming target. An entry another process
// adds to target while commit() runs may be lost.

#include <string>

namespace cellstress::io {

class OutputFolder {
 public:
  explicit OutputFolder(const std::string& target);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  // The staged folder: where the output is written until commit().
  const std::string& path() const { return staged_; }
  // The target as an absolute path with symbolic links resolved.
  const std::string& target() const { return target_; }
  // Where to write a file given as `file`: its place in the staged folder
  // when file lies inside the target, else file itself.
  std::string staged_path_of(const std::string& file) const;

  void commit();

 private:
  std::string target_, staged_;
  int cleanup_slot_ = -1;  // registration for removal on a signal
  bool committed_ = false;
};

}  // namespace cellstress::io
