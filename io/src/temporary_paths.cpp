#include "temporary_paths.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <mutex>
#include <system_error>

namespace fs = std::filesystem;

namespace cellstress::io::detail {
namespace {

// The handler may run at any instruction of any thread, so the registry is a
// fixed array read with atomics, and removal uses only async-signal-safe
// system calls (no allocation, no stdio, no std::filesystem).
enum SlotState : int { slot_free, slot_filling, slot_active };
struct Slot {
  std::atomic<int> state{slot_free};
  char path[PATH_MAX];
};
// More temporaries than this at once are not removed on a signal; a later
// run removes them as stale. Programs here hold a handful at a time.
constexpr int slot_count = 64;
Slot slots[slot_count];

constexpr int cleanup_signals[] = {SIGINT, SIGTERM, SIGHUP};

// Removes name (relative to dir_fd) and, for a folder, everything in it.
void remove_at(int dir_fd, const char* name, int depth) {
  if (::unlinkat(dir_fd, name, 0) == 0 || errno == ENOENT) return;
  if (errno != EISDIR || depth > 32) return;
  const int fd = ::openat(dir_fd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return;
  alignas(dirent64) char buffer[4096];
  for (ssize_t n; (n = ::getdents64(fd, buffer, sizeof buffer)) > 0;)
    for (ssize_t offset = 0; offset < n;) {
      const auto* entry = reinterpret_cast<const dirent64*>(buffer + offset);
      offset += entry->d_reclen;
      const char* child = entry->d_name;
      if (std::strcmp(child, ".") != 0 && std::strcmp(child, "..") != 0) remove_at(fd, child, depth + 1);
    }
  ::close(fd);
  ::unlinkat(dir_fd, name, AT_REMOVEDIR);
}

void remove_registered_and_reraise(int signal) {
  const int saved_errno = errno;
  for (Slot& slot : slots) {
    if (slot.state.load(std::memory_order_acquire) != slot_active) continue;
    // Other threads may still be creating files in a folder being removed:
    // a few passes catch those that appear meanwhile.
    for (int pass = 0; pass < 8 && ::access(slot.path, F_OK) == 0; ++pass) remove_at(AT_FDCWD, slot.path, 0);
  }
  errno = saved_errno;
  // SA_RESETHAND restored the default action; the signal is blocked until
  // this handler returns, and then ends the process.
  ::raise(signal);
}

void install_handlers() {
  for (const int signal : cleanup_signals) {
    struct sigaction current {};
    if (::sigaction(signal, nullptr, &current) != 0 || current.sa_handler != SIG_DFL) continue;
    struct sigaction action {};
    action.sa_handler = remove_registered_and_reraise;
    sigemptyset(&action.sa_mask);
    for (const int other : cleanup_signals) sigaddset(&action.sa_mask, other);
    action.sa_flags = SA_RESETHAND | SA_RESTART;
    ::sigaction(signal, &action, nullptr);
  }
}

}  // namespace

int register_temporary(const std::string& path) {
  static std::once_flag installed;
  std::call_once(installed, install_handlers);
  if (path.size() >= PATH_MAX) return -1;
  for (int k = 0; k < slot_count; ++k) {
    int expected = slot_free;
    if (!slots[k].state.compare_exchange_strong(expected, slot_filling, std::memory_order_acquire)) continue;
    std::memcpy(slots[k].path, path.c_str(), path.size() + 1);
    slots[k].state.store(slot_active, std::memory_order_release);
    return k;
  }
  return -1;
}

void unregister_temporary(int slot) {
  if (slot >= 0) slots[slot].state.store(slot_free, std::memory_order_release);
}

bool is_stale_temporary(std::string_view name, std::string_view prefix) {
  if (name.size() <= prefix.size() || name.substr(0, prefix.size()) != prefix) return false;
  const std::string_view digits = name.substr(prefix.size());
  pid_t pid = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), pid);
  if (error != std::errc() || end != digits.data() + digits.size() || pid <= 0) return false;
  return ::kill(pid, 0) != 0 && errno == ESRCH;
}

void remove_stale_temporaries(const fs::path& dir, std::string_view prefix) {
  std::error_code error;
  for (fs::directory_iterator it(dir, error), end; !error && it != end; it.increment(error))
    if (is_stale_temporary(it->path().filename().native(), prefix)) {
      std::error_code ignored;  // another run may be removing it too
      fs::remove_all(it->path(), ignored);
    }
}

}  // namespace cellstress::io::detail
