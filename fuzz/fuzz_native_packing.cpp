// Fuzzes read_native_packing: any input must either parse or throw
// InputError. What parses must survive write -> read unchanged.
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "cellstress/io/input_error.hpp"
#include "cellstress/io/native_format.hpp"

using namespace cellstress::io;

namespace {

std::string written(const Packing& packing) {
  std::ostringstream out;
  write_native_packing(packing, out);
  return out.str();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  Packing packing;
  try {
    packing = read_native_packing(in, "fuzz");
  } catch (const InputError&) {
    return 0;
  }
  const std::string first = written(packing);
  std::istringstream again(first);
  if (written(read_native_packing(again, "fuzz")) != first) std::abort();
  return 0;
}
