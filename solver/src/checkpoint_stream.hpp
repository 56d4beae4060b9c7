#pragma once
// The byte streams of a checkpoint's payload: values and arrays appended in
// the machine's byte order (checkpoint.cpp checks it with a marker), read
// back in the same order. A read beyond the payload, or an array longer
// than what is left, throws CheckpointFormatError saying what; the caller
// names the file.

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace cellstress::solver {

struct CheckpointFormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class CheckpointWriter {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void put(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    bytes_.append(s);
  }
  template <class T>
  void put(const std::vector<T>& a) {
    put(static_cast<std::uint64_t>(a.size()));
    bytes_.append(reinterpret_cast<const char*>(a.data()), a.size() * sizeof(T));
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class CheckpointReader {
 public:
  // Reads bytes[begin, end).
  CheckpointReader(const std::string& bytes, std::size_t begin, std::size_t end)
      : bytes_(bytes), pos_(begin), end_(end) {}
  template <class T>
  void get(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof v);
    std::memcpy(&v, bytes_.data() + pos_, sizeof v);
    pos_ += sizeof v;
  }
  void get(std::string& s) {
    std::uint64_t n = 0;
    get(n);
    need(n);
    s.assign(bytes_.data() + pos_, n);
    pos_ += n;
  }
  template <class T>
  void get(std::vector<T>& a) {
    std::uint64_t n = 0;
    get(n);
    if (n > (end_ - pos_) / sizeof(T)) fail("array length beyond the end of the file");
    a.resize(n);
    std::memcpy(a.data(), bytes_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
  }
  [[noreturn]] static void fail(const std::string& what) { throw CheckpointFormatError(what); }
  bool at_end() const { return pos_ == end_; }

 private:
  void need(std::size_t n) const {
    if (n > end_ - pos_) fail("truncated");
  }
  const std::string& bytes_;
  std::size_t pos_, end_;
};

}  // namespace cellstress::solver
