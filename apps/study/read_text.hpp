#pragma once
// read_text(path): the whole content of a file, or "" when it cannot be
// opened (a job file not written yet). read_json(path): the file parsed as
// JSON, or null when it cannot be opened or parsed (a job that did not finish).

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace cellstress::study {

std::string read_text(const std::filesystem::path& path);
nlohmann::json read_json(const std::filesystem::path& path);

}  // namespace cellstress::study
