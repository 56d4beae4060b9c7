#pragma once
// write_file_atomically(path, fill): fill() writes the whole content to a
// stream; it lands in a temporary file beside path, which is flushed to disk
// and renamed over path. A reader (or a resumed run) sees either the old file
// or the complete new one, never a torn one. On any error (including an
// exception from fill) the temporary file is removed, path is untouched, and
// std::runtime_error names the path.

#include <functional>
#include <ostream>
#include <string>

namespace cellstress::io {

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& fill);

}  // namespace cellstress::io
