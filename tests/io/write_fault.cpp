// Preloaded (LD_PRELOAD) into a program under test to make a write fail:
// with CELLSTRESS_FAIL_WRITE=K in the environment, the K-th regular file the
// process writes to (counted in the order of their first write) fills the
// disk halfway through: its first write() is cut to half its bytes and every
// later write() to it fails with ENOSPC. Other files, and programs without
// the variable, are not touched.
#include <dlfcn.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <mutex>
#include <set>
#include <utility>

namespace {

using WriteFunction = ssize_t (*)(int, const void*, size_t);

std::mutex mutex;
std::set<std::pair<dev_t, ino_t>> files_seen;
std::pair<dev_t, ino_t> failing_file{0, 0};

long failing_index() {
  static const long index = [] {
    const char* text = std::getenv("CELLSTRESS_FAIL_WRITE");
    return text ? std::atol(text) : 0L;
  }();
  return index;
}

}  // namespace

extern "C" ssize_t write(int fd, const void* data, size_t size) {
  static const auto real_write = reinterpret_cast<WriteFunction>(dlsym(RTLD_NEXT, "write"));
  struct stat status {};
  if (failing_index() > 0 && ::fstat(fd, &status) == 0 && S_ISREG(status.st_mode)) {
    const std::pair<dev_t, ino_t> file{status.st_dev, status.st_ino};
    const std::lock_guard<std::mutex> lock(mutex);
    if (files_seen.insert(file).second && static_cast<long>(files_seen.size()) == failing_index()) {
      failing_file = file;
      return real_write(fd, data, size / 2);
    }
    if (file == failing_file) {
      errno = ENOSPC;
      return -1;
    }
  }
  return real_write(fd, data, size);
}
