#include "cellstress/solver/checkpoint.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

#include "cellstress/io/atomic_file.hpp"
#include "cellstress/io/input_error.hpp"
#include "checkpoint_stream.hpp"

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

// Parameters and protocol state in one fixed order, for both directions;
// the engine's state (Engine::write_checkpoint) comes between `head` and
// `tail`. Version 1 ends with the engine's state; version 2 adds the polish
// parameters and bookkeeping, version 3 the polish's iteration limit. A
// version-1 run was made without the polish and continues without it.
template <class Field, class P, class S>
void head(Field& f, P& p, S& s) {
  int protocol = static_cast<int>(p.protocol);
  f(protocol);
  p.protocol = static_cast<Protocol>(protocol);
  f(p.mu), f(p.n_discs), f(p.seed), f(p.kn), f(p.kt_over_kn), f(p.restitution), f(p.local_damping), f(p.drag);
  f(p.density), f(p.phi0), f(p.r_min), f(p.r_max), f(p.dt_fraction), f(p.skin), f(p.strain_rate);
  f(p.max_strain_per_step), f(p.inertial_number), f(p.hold_target), f(p.hold_band), f(p.sigma_c_over_kn);
  f(p.ek_over_kn), f(p.max_steps);
  int phase = static_cast<int>(s.phase);
  f(phase);
  if (phase < static_cast<int>(Phase::disperse) || phase > static_cast<int>(Phase::hold))
    CheckpointReader::fail("unknown phase " + std::to_string(phase));
  s.phase = static_cast<Phase>(phase);
  f(s.step), f(s.strain_rate), f(s.rate_level), f(s.steps_at_level), f(s.inertial_at_load_end);
  // The stop reason by its name, empty while running (as since version 1).
  std::string stop_reason = s.stop_reason == StopReason::running ? "" : to_string(s.stop_reason);
  f(stop_reason);
  s.stop_reason = StopReason::running;
  for (StopReason reason : {StopReason::stable, StopReason::max_steps})
    if (stop_reason == to_string(reason)) s.stop_reason = reason;
  if (s.stop_reason == StopReason::running && !stop_reason.empty())
    CheckpointReader::fail("unknown stop reason '" + stop_reason + "'");
}

template <class Field, class P, class S>
void tail(Field& f, P& p, S& s, std::uint32_t version) {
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
  CheckpointWriter w;
  Params p = run.params();
  CompressionState s = run.state();
  auto put = [&w](const auto& v) { w.put(v); };
  head(put, p, s);
  run.engine().write_checkpoint(w);
  tail(put, p, s, checkpoint_version);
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
  try {
    CheckpointReader r(bytes, header, header + size);
    Params p;
    CompressionState s;
    Engine e;
    auto get = [&r](auto& v) { r.get(v); };
    head(get, p, s);
    e.read_checkpoint(r, engine_settings(p));  // the physical parameters are all in the head
    tail(get, p, s, version);
    if (!r.at_end()) r.fail("unread bytes at the end");
    if (static_cast<long>(e.size()) != p.n_discs) r.fail("inconsistent array sizes");
    try {
      validate(p);
    } catch (const std::invalid_argument& error) {
      r.fail(std::string("invalid parameters: ") + error.what());
    }
    return Compression(p, std::move(e), std::move(s));
  } catch (const CheckpointFormatError& error) {
    throw io::InputError(path, std::string("corrupt checkpoint: ") + error.what());
  }
}

}  // namespace cellstress::solver
