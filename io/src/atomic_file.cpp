#include "cellstress/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <streambuf>
#include <utility>
#include <filesystem>
#include <vector>

#include "temporary_paths.hpp"

namespace cellstress::io {
namespace {

// A stream buffer that hands full blocks to an AtomicFile.
class AtomicFileBuffer : public std::streambuf {
 public:
  explicit AtomicFileBuffer(AtomicFile& file) : file_(file), block_(1u << 16) {
    setp(block_.data(), block_.data() + block_.size());
  }
  int sync() override {
    file_.write(std::string_view(pbase(), static_cast<std::size_t>(pptr() - pbase())));
    setp(block_.data(), block_.data() + block_.size());
    return 0;
  }

 protected:
  int_type overflow(int_type c) override {
    sync();
    if (!traits_type::eq_int_type(c, traits_type::eof())) sputc(traits_type::to_char_type(c));
    return traits_type::not_eof(c);
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (n > epptr() - pptr()) {
      sync();
      file_.write(std::string_view(s, static_cast<std::size_t>(n)));
      return n;
    }
    std::memcpy(pptr(), s, static_cast<std::size_t>(n));
    pbump(static_cast<int>(n));
    return n;
  }

 private:
  AtomicFile& file_;
  std::vector<char> block_;
};

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  const std::filesystem::path target(path_);
  const std::string prefix = target.filename().string() + ".tmp.";
  // Temporaries of this path left by killed runs.
  detail::remove_stale_temporaries(target.has_parent_path() ? target.parent_path() : ".", prefix);
  temporary_ = path_ + ".tmp." + std::to_string(::getpid());
  cleanup_slot_ = detail::register_temporary(temporary_);
  fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd_ < 0) {
    const int open_errno = errno;
    detail::unregister_temporary(cleanup_slot_);
    throw std::runtime_error(path_ + ": cannot create " + temporary_ + ": " + std::strerror(open_errno));
  }
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) {
    ::close(fd_);
    std::remove(temporary_.c_str());
  }
  detail::unregister_temporary(cleanup_slot_);
}

void AtomicFile::write(std::string_view bytes) {
  if (fd_ < 0) throw std::logic_error(path_ + ": write after commit");
  while (!bytes.empty()) {
    const ssize_t written = ::write(fd_, bytes.data(), bytes.size());
    if (written < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(path_ + ": write failed: " + std::strerror(errno));
    }
    bytes.remove_prefix(static_cast<std::size_t>(written));
  }
}

void AtomicFile::commit() {
  if (fd_ < 0) throw std::logic_error(path_ + ": committed twice");
  if (::fsync(fd_) != 0) throw std::runtime_error(path_ + ": fsync failed: " + std::strerror(errno));
  const int fd = fd_;
  fd_ = -1;
  const bool closed = ::close(fd) == 0;
  const int close_errno = errno;
  if (!closed || std::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const std::string why = std::strerror(closed ? errno : close_errno);
    std::remove(temporary_.c_str());
    detail::unregister_temporary(std::exchange(cleanup_slot_, -1));
    throw std::runtime_error(path_ + (closed ? ": cannot rename " + temporary_ + " into place: " : ": close failed: ") +
                             why);
  }
  detail::unregister_temporary(std::exchange(cleanup_slot_, -1));
}

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& fill) {
  AtomicFile file(path);
  {
    AtomicFileBuffer buffer(file);
    std::ostream out(&buffer);
    out.exceptions(std::ios::badbit);  // a failed write throws its own message
    fill(out);
    out.flush();
    if (!out) throw std::runtime_error(path + ": write failed");
  }
  file.commit();
}

}  // namespace cellstress::io
