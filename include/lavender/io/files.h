// Writing results so that an interrupted program never leaves a half-written
// file: everything goes to a temporary file beside the target, then is renamed.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace lavender::io {

// Writes `content` to `file` atomically (temporary file, then rename),
// creating parent folders. Throws std::runtime_error naming the file on failure.
void write_file_atomic(const std::filesystem::path& file, std::string_view content);

// Reads a whole file; throws InputError naming the file when it cannot.
std::string read_file(const std::filesystem::path& file);

}  // namespace lavender::io
