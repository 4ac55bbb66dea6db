// What every fuzz target shares: the input's bytes as files in a folder of
// this process's own, and the one rule of the targets: an entry point may
// reject its input only with lavender::InputError. Anything else (another
// exception, a crash, undefined behaviour, a leak, a hang) is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <string>
#include <string_view>

#include "lavender/common/error.h"

namespace lavender::fuzz {

// The input's bytes as a string.
inline std::string_view bytes(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// A folder for this process alone, emptied on every call so that no file of
// an earlier input is left in it; removed at exit.
const std::filesystem::path& fresh_folder();

// Writes `content` to `folder`/name and returns its path.
std::filesystem::path write_input(const std::filesystem::path& folder, const std::string& name,
                                  std::string_view content);

// Aborts naming what went wrong, so that libFuzzer records the input as a crash.
[[noreturn]] void finding(const std::string& what);
[[noreturn]] void escaped(const std::exception& e);

// Runs `load`; an InputError is the expected rejection of a bad input, any
// other exception is a finding.
template <class F>
void expect_only_input_errors(F&& load) {
  try {
    load();
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    escaped(e);
  }
}

}  // namespace lavender::fuzz
