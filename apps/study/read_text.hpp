#pragma once
// read_text(path): the whole content of a file, or "" when it cannot be
// opened (a job file not written yet).

#include <filesystem>
#include <string>

namespace cellstress::study {

std::string read_text(const std::filesystem::path& path);

}  // namespace cellstress::study
