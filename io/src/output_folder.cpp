#include "cellstress/io/output_folder.hpp"

#include <fcntl.h>
#include <stdio.h>  // renameat2
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "temporary_paths.hpp"

namespace fs = std::filesystem;

namespace cellstress::io {
namespace {

// Absolute, symbolic links resolved (so the staged folder lands beside the
// real folder, on its file system), no trailing separator.
fs::path resolved(const std::string& target) {
  std::error_code error;
  fs::path path = fs::weakly_canonical(fs::absolute(target), error).lexically_normal();
  if (error) throw std::runtime_error(target + ": cannot resolve the output folder: " + error.message());
  if (!path.has_filename()) path = path.parent_path();
  if (!path.has_filename() || path == path.root_path())
    throw std::runtime_error(target + ": the root folder cannot be an output folder");
  return path;
}

std::string staged_prefix(const fs::path& target) { return "." + target.filename().string() + ".partial-"; }
// Where the earlier output waits while it is replaced in two steps (a file
// system without RENAME_EXCHANGE).
std::string aside_prefix(const fs::path& target) { return "." + target.filename().string() + ".replaced-"; }

// An earlier output set aside by a process that ended before the new one
// moved in goes back; one set aside when the new one is in place goes.
void settle_set_aside(const fs::path& target) {
  const std::string prefix = aside_prefix(target);
  std::error_code error;
  for (fs::directory_iterator it(target.parent_path(), error), end; !error && it != end; it.increment(error)) {
    if (!detail::is_stale_temporary(it->path().filename().native(), prefix)) continue;
    std::error_code ignored;
    if (fs::exists(target, ignored) || ::rename(it->path().c_str(), target.c_str()) != 0) fs::remove_all(it->path(), ignored);
  }
}

// A name of the form X.tmp.PID (an io::AtomicFile temporary) of a process
// that no longer exists: left by a killed run, not carried over.
bool is_stale_file_temporary(const std::string& name) {
  const std::size_t at = name.rfind(".tmp.");
  return at != std::string::npos && detail::is_stale_temporary(name, std::string_view(name).substr(0, at + 5));
}

void sync_folder(const std::string& folder, const std::string& target) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  const bool synced = fd >= 0 && ::fsync(fd) == 0;
  const int sync_errno = errno;
  if (fd >= 0) ::close(fd);
  if (!synced) throw std::runtime_error(target + ": cannot flush " + folder + ": " + std::strerror(sync_errno));
}

}  // namespace

OutputFolder::OutputFolder(const std::string& target) {
  const fs::path real_target = resolved(target);
  target_ = real_target.string();
  std::error_code error;
  const fs::file_status status = fs::status(real_target, error);
  if (fs::exists(status) && !fs::is_directory(status))
    throw std::runtime_error(target_ + ": exists and is not a folder");
  const fs::path parent = real_target.parent_path();
  fs::create_directories(parent, error);
  if (error) throw std::runtime_error(target_ + ": cannot create the folder: " + error.message());
  settle_set_aside(real_target);
  detail::remove_stale_temporaries(parent, staged_prefix(real_target));
  staged_ = (parent / (staged_prefix(real_target) + std::to_string(::getpid()))).string();
  fs::remove_all(staged_, error);  // left by an earlier process with this PID
  cleanup_slot_ = detail::register_temporary(staged_);
  if (::mkdir(staged_.c_str(), 0777) != 0) {
    const int mkdir_errno = errno;
    detail::unregister_temporary(cleanup_slot_);
    throw std::runtime_error(target_ + ": cannot create " + staged_ + ": " + std::strerror(mkdir_errno));
  }
}

OutputFolder::~OutputFolder() {
  if (!committed_) {
    std::error_code ignored;
    fs::remove_all(staged_, ignored);
  }
  detail::unregister_temporary(cleanup_slot_);
}

std::string OutputFolder::staged_path_of(const std::string& file) const {
  std::error_code error;
  const fs::path path = fs::weakly_canonical(fs::absolute(file), error).lexically_normal();
  if (error) return file;
  const fs::path inside = path.lexically_relative(target_);
  if (inside.empty() || inside == "." || *inside.begin() == "..") return file;
  return (fs::path(staged_) / inside).string();
}

void OutputFolder::commit() {
  if (committed_) throw std::logic_error(target_ + ": committed twice");
  std::error_code error;
  const bool replacing = fs::is_directory(target_, error);
  if (replacing) {
    fs::permissions(staged_, fs::status(target_, error).permissions(), error);
    fs::directory_iterator entries(target_, error), end;
    for (; !error && entries != end; entries.increment(error)) {
      const fs::directory_entry& entry = *entries;
      const std::string name = entry.path().filename().string();
      const fs::path staged_entry = fs::path(staged_) / name;
      if (fs::exists(fs::symlink_status(staged_entry)) || is_stale_file_temporary(name)) continue;
      fs::copy(entry.path(), staged_entry,
               fs::copy_options::recursive | fs::copy_options::create_hard_links | fs::copy_options::copy_symlinks,
               error);
      if (error) throw std::runtime_error(target_ + ": cannot keep " + name + " of the earlier folder: " + error.message());
    }
    if (error) throw std::runtime_error(target_ + ": cannot read the earlier folder: " + error.message());
  }
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(staged_))
    if (entry.is_directory() && !entry.is_symlink()) sync_folder(entry.path().string(), target_);
  sync_folder(staged_, target_);
  std::string earlier = staged_;  // where the earlier output is once the new one is in place
  bool moved = replacing ? ::renameat2(AT_FDCWD, staged_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) == 0
                         : ::rename(staged_.c_str(), target_.c_str()) == 0;
  if (!moved && replacing && (errno == EINVAL || errno == ENOSYS)) {
    // No RENAME_EXCHANGE here (NFS): the earlier output steps aside first,
    // so for a moment there is no target; a run that ends in between leaves
    // the earlier output aside, and the next OutputFolder puts it back.
    earlier = (fs::path(target_).parent_path() / (aside_prefix(target_) + std::to_string(::getpid()))).string();
    moved = ::rename(target_.c_str(), earlier.c_str()) == 0;
    if (moved && ::rename(staged_.c_str(), target_.c_str()) != 0) {
      const int rename_errno = errno;
      ::rename(earlier.c_str(), target_.c_str());
      errno = rename_errno;
      moved = false;
    }
  }
  if (!moved)
    throw std::runtime_error(target_ + ": cannot move the new output into place: " + std::strerror(errno));
  committed_ = true;
  fs::remove_all(earlier, error);
  detail::unregister_temporary(std::exchange(cleanup_slot_, -1));
  sync_folder(fs::path(target_).parent_path().string(), target_);
}

}  // namespace cellstress::io
