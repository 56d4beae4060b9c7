#pragma once
// content_hash: what binds files to each other, XXH3-64 of a file's bytes
// (libxxhash). cellify records it for each table it writes and for the
// packing file(s) it read (docs/cell-tables.md); readers compare.
//
// ContentHash: bytes added piece by piece, in order; value() is the hash of
// all of them together (the same as hashing them at once).
// content_hash(bytes): the hash of one buffer.
// content_hash(in, name): reads `in` to its end; throws an InputError
// naming `name` when the stream fails before its end.
// hash_text(h): 16 lowercase hex digits, most significant first (XXH3's
// canonical, big-endian form); parse_hash_text reads exactly that back and
// gives nullopt for anything else.

#include <cstdint>
#include <istream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

struct XXH3_state_s;

namespace cellstress::io {

class ContentHash {
 public:
  ContentHash();
  ~ContentHash();
  ContentHash(const ContentHash&) = delete;
  ContentHash& operator=(const ContentHash&) = delete;

  void add(std::string_view bytes);
  std::uint64_t value() const;

 private:
  XXH3_state_s* state_;
};

std::uint64_t content_hash(std::string_view bytes);
std::uint64_t content_hash(std::istream& in, const std::string& name);

std::string hash_text(std::uint64_t hash);
std::optional<std::uint64_t> parse_hash_text(std::string_view text);

}  // namespace cellstress::io
