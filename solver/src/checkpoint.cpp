#include "cellstress/solver/checkpoint.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <type_traits>

#include "cellstress/io/atomic_file.hpp"
#include "cellstress/io/input_error.hpp"

namespace cellstress::solver {
namespace {

constexpr char magic[] = "cellstress-compress-checkpoint";
constexpr std::uint32_t endian_marker = 0x01020304;

std::uint64_t fnv1a(const char* data, std::size_t size) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t k = 0; k < size; ++k) {
    h ^= static_cast<unsigned char>(data[k]);
    h *= 1099511628211ull;
  }
  return h;
}

class Writer {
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

class Reader {
 public:
  Reader(const std::string& path, const std::string& bytes, std::size_t begin, std::size_t end)
      : path_(path), bytes_(bytes), pos_(begin), end_(end) {}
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
  [[noreturn]] void fail(const std::string& what) const {
    throw io::InputError(path_, "corrupt checkpoint: " + what);
  }
  bool at_end() const { return pos_ == end_; }

 private:
  void need(std::size_t n) const {
    if (n > end_ - pos_) fail("truncated");
  }
  const std::string& path_;
  const std::string& bytes_;
  std::size_t pos_, end_;
};

// Parameters, state and engine in one fixed order, for both directions.
// Version 1 ends with the engine's totals; version 2 adds the polish
// parameters and bookkeeping, version 3 the polish's iteration limit. A
// version-1 run was made without the polish and continues without it.
template <class Io, class P, class S, class E>
void fields(Io& io, P& p, S& s, E& e, std::uint32_t version) {
  auto& f = io;
  int protocol = static_cast<int>(p.protocol);
  f(protocol);
  p.protocol = static_cast<Protocol>(protocol);
  f(p.mu), f(p.n_discs), f(p.seed), f(p.kn), f(p.kt_over_kn), f(p.restitution), f(p.local_damping), f(p.drag);
  f(p.density), f(p.phi0), f(p.r_min), f(p.r_max), f(p.dt_fraction), f(p.skin), f(p.strain_rate);
  f(p.max_strain_per_step), f(p.inertial_number), f(p.hold_target), f(p.hold_band), f(p.sigma_c_over_kn);
  f(p.ek_over_kn), f(p.max_steps);
  int phase = static_cast<int>(s.phase);
  f(phase);
  s.phase = static_cast<Phase>(phase);
  f(s.step), f(s.strain_rate), f(s.rate_level), f(s.steps_at_level), f(s.inertial_at_load_end), f(s.stop_reason);
  f(e.x), f(e.y), f(e.vx), f(e.vy), f(e.omega), f(e.r), f(e.fx), f(e.fy), f(e.torque), f(e.mass), f(e.inertia);
  f(e.id), f(e.lx), f(e.ly), f(e.row), f(e.pj), f(e.psx), f(e.psy), f(e.pxi), f(e.pout);
  f(e.pfn), f(e.x_ref), f(e.y_ref), f(e.lx_ref), f(e.ly_ref), f(e.rebuilds);
  f(e.totals.sxx), f(e.totals.syy), f(e.totals.sxy), f(e.totals.syx), f(e.totals.kinetic), f(e.totals.elastic);
  f(e.totals.contacts), f(e.totals.max_overlap);
  if (version < 2) {
    p.polish = false;
    return;
  }
  f(p.polish), f(p.polish_tolerance), f(p.polish_at_ek_over_kn), f(p.confirm_crossings), f(p.polish_attempts_at_rest);
  f(s.confirm_until), f(s.next_polish_step), f(s.polish_attempts), f(s.failed_confirmations);
  f(s.windows_at_rest);
  auto& r = s.last_polish;
  f(r.before.force), f(r.before.torque), f(r.after.force), f(r.after.torque), f(r.floor), f(r.iterations);
  f(r.sliding), f(r.contacts), f(r.backbone), f(r.converged), f(r.message);
  if (version < 3) return;
  f(p.polish_max_iterations);
}

}  // namespace

void save_checkpoint(const Compression& run, const std::string& path) {
  Writer w;
  Params p = run.params();
  CompressionState s = run.state();
  Engine e = run.engine();
  auto put = [&w](auto& v) { w.put(v); };
  fields(put, p, s, e, checkpoint_version);
  const std::string& payload = w.bytes();
  io::write_file_atomically(path, [&](std::ostream& out) {
    out.write(magic, sizeof magic);
    const std::uint32_t version = checkpoint_version;
    out.write(reinterpret_cast<const char*>(&endian_marker), sizeof endian_marker);
    out.write(reinterpret_cast<const char*>(&version), sizeof version);
    const std::uint64_t size = payload.size(), sum = fnv1a(payload.data(), payload.size());
    out.write(reinterpret_cast<const char*>(&size), sizeof size);
    out.write(payload.data(), static_cast<std::streamsize>(payload.size()));
    out.write(reinterpret_cast<const char*>(&sum), sizeof sum);
  });
}

Compression load_checkpoint(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::InputError(path, "cannot open checkpoint");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t header = sizeof magic + 4 + 4 + 8;
  if (bytes.size() < header || std::memcmp(bytes.data(), magic, sizeof magic) != 0)
    throw io::InputError(path, "not a compress checkpoint");
  std::uint32_t marker = 0, version = 0;
  std::uint64_t size = 0, sum = 0;
  std::memcpy(&marker, bytes.data() + sizeof magic, 4);
  std::memcpy(&version, bytes.data() + sizeof magic + 4, 4);
  std::memcpy(&size, bytes.data() + sizeof magic + 8, 8);
  if (marker != endian_marker) throw io::InputError(path, "checkpoint written on a machine of other byte order");
  if (version < 1 || version > checkpoint_version)
    throw io::InputError(path, "checkpoint version " + std::to_string(version) + ", this program reads versions 1 to " +
                                   std::to_string(checkpoint_version));
  if (size != bytes.size() - header - 8) throw io::InputError(path, "corrupt checkpoint: truncated or padded");
  std::memcpy(&sum, bytes.data() + header + size, 8);
  if (sum != fnv1a(bytes.data() + header, size)) throw io::InputError(path, "corrupt checkpoint: checksum mismatch");
  Reader r(path, bytes, header, header + size);
  Params p;
  CompressionState s;
  Engine e;
  auto get = [&r](auto& v) { r.get(v); };
  fields(get, p, s, e, version);
  if (!r.at_end()) r.fail("unread bytes at the end");
  const std::size_t n = e.x.size();
  const bool sizes_ok = e.y.size() == n && e.r.size() == n && e.id.size() == n && e.row.size() == n + 1 &&
                        e.x_ref.size() == n && static_cast<std::size_t>(e.row.back()) == e.pj.size() &&
                        e.pxi.size() == e.pj.size() && static_cast<long>(n) == p.n_discs;
  if (!sizes_ok) r.fail("inconsistent array sizes");
  for (auto j : e.pj)
    if (j < 0 || static_cast<std::size_t>(j) >= n) r.fail("neighbour index out of range");
  try {
    validate(p);
  } catch (const std::invalid_argument& error) {
    r.fail(std::string("invalid parameters: ") + error.what());
  }
  e.settings = engine_settings(p);
  e.restore_derived();
  return Compression(p, std::move(e), std::move(s));
}

}  // namespace cellstress::solver
