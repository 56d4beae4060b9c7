#pragma once
// Files that appear complete or not at all.
//
// AtomicFile(path): the bytes given to write() land in a temporary file
// beside path; commit() flushes it to disk (fsync) and renames it over path.
// A reader (or a resumed run) sees either the old file or the complete new
// one, never a torn one. An AtomicFile destroyed before commit() (an error
// on the way) removes its temporary file and leaves path untouched. Errors
// are std::runtime_error naming the path.
//
// The temporary is PATH.tmp.PID. It is removed when the program is ended by
// SIGINT, SIGTERM or SIGHUP; after a SIGKILL, the next AtomicFile for the
// same path removes the PATH.tmp.PID of processes that no longer exist.
//
// write_file_atomically(path, fill): the same for content that fill()
// writes to a stream.

#include <functional>
#include <ostream>
#include <string>
#include <string_view>

namespace cellstress::io {

class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(std::string_view bytes);
  void commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_, temporary_;
  int fd_ = -1;
  int cleanup_slot_ = -1;  // registration for removal on a signal
};

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& fill);

}  // namespace cellstress::io
