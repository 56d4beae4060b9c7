#pragma once
// Checkpoints of a compression run: the full state (parameters, the protocol
// state and step counter, and the engine's own part, which it writes and
// reads itself: every disc array in its current order, the neighbour list
// with the tangential springs, the rebuild reference), so that a resumed run
// is bit-identical to an uninterrupted one.
//
// Binary, little-endian as on the machine that wrote it (checked by a
// marker), versioned, with an FNV-1a checksum over the payload. Written
// atomically. Reading a file that is not a checkpoint, of another version,
// truncated or corrupt throws io::InputError naming the file.
// (The random generator is used only for the start, so its state is not needed.)

#include <string>

#include "cellstress/solver/compression.hpp"

namespace cellstress::solver {

// 2: polish parameters and state; 3: the polish's iteration limit. Older
// files are still read: a version-1 run continues without the polish, as it
// was made; a version-2 run with the limit it was made with (50).
inline constexpr unsigned checkpoint_version = 3;

void save_checkpoint(const Compression& run, const std::string& path);
Compression load_checkpoint(const std::string& path);

}  // namespace cellstress::solver
