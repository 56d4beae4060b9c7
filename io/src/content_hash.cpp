#include "cellstress/io/content_hash.hpp"

// On x86-64 the library picks the widest vector unit at run time (AVX2 has
// half the instructions of the SSE2 baseline: hashing cellify's tables
// cost 3 % of its instructions with SSE2).
#if defined(__x86_64__)
#include <xxh_x86dispatch.h>
#else
#include <xxhash.h>
#endif

#include <charconv>
#include <new>
#include <vector>

#include "cellstress/io/input_error.hpp"

namespace cellstress::io {

ContentHash::ContentHash() : state_(XXH3_createState()) {
  if (state_ == nullptr) throw std::bad_alloc();
  XXH3_64bits_reset(state_);
}

ContentHash::~ContentHash() { XXH3_freeState(state_); }

void ContentHash::add(std::string_view bytes) { XXH3_64bits_update(state_, bytes.data(), bytes.size()); }

std::uint64_t ContentHash::value() const { return XXH3_64bits_digest(state_); }

std::uint64_t content_hash(std::string_view bytes) { return XXH3_64bits(bytes.data(), bytes.size()); }

std::uint64_t content_hash(std::istream& in, const std::string& name) {
  ContentHash hash;
  std::vector<char> block(1u << 16);
  while (in) {
    in.read(block.data(), static_cast<std::streamsize>(block.size()));
    hash.add(std::string_view(block.data(), static_cast<std::size_t>(in.gcount())));
  }
  if (!in.eof()) throw InputError(name, "read failed");
  return hash.value();
}

std::string hash_text(std::uint64_t hash) {
  std::string text(16, '0');
  char digits[16];
  const auto end = std::to_chars(digits, digits + 16, hash, 16).ptr;
  const auto length = static_cast<std::size_t>(end - digits);
  text.replace(16 - length, length, digits, length);
  return text;
}

std::optional<std::uint64_t> parse_hash_text(std::string_view text) {
  if (text.size() != 16) return std::nullopt;
  for (const char c : text)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return std::nullopt;
  std::uint64_t hash = 0;
  std::from_chars(text.data(), text.data() + text.size(), hash, 16);
  return hash;
}

}  // namespace cellstress::io
