// A model file's zip container checked before torch reads it. libtorch
// 1.13's importer trusts the archive's contents: bytes changed inside a
// record (the pickled weights, the TorchScript type names) can make it read
// through a bad pointer (found by tests/fuzz/), and its zip reader does not
// check CRC-32s. save() writes every record with its CRC-32 (stored, or
// deflated for the code records), so a file damaged after it was written
// fails here.
// This catches corruption, not a file crafted with valid CRCs: model files
// are trusted to come from `lavender train`.
#pragma once

#include <string>
#include <string_view>

namespace lavender::nn {

// Throws InputError "<name>: not a readable model file (<why>)" unless
// `bytes` is a zip archive whose every record is stored or deflated, lies
// inside the file, and matches its CRC-32. `written_by` names what writes
// such archives, for the message about a file that is no zip at all.
void check_archive_integrity(std::string_view bytes, const std::string& name,
                             const std::string& written_by = "lavender train");

}  // namespace lavender::nn
