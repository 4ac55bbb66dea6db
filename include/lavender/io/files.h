// Files in and out, the one place that checks them.
//
// Inputs: every reader checks its file or folder here first, so that a
// missing file, a folder where a file belongs, an empty file or an
// unreadable one gives the same message, with the path and the reason,
// wherever it is read. `what` names what the path should be ("world file",
// "URDF file", "dataset folder") in the message about the wrong kind.
//
// Outputs: a folder is created and checked writable before any work that
// fills it; results are written atomically (a temporary file beside the
// target, then a rename), so an interrupted program never leaves a
// half-written file. Failures name the path and the system's reason.
//
// Every failure is an InputError (exit status 2): each is a path a user gave,
// or one below it.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace lavender::io {

// Throws InputError "<file>: no such file", "<file>: is a folder, not a
// <what>", "<file>: the file is empty" or "<file>: cannot read (<reason>)".
// Pipes and devices pass (their size is unknown until read; read_file
// checks that what they gave is not empty).
void check_input_file(const std::filesystem::path& file, std::string_view what = "file");

// check_input_file, then the whole content.
std::string read_file(const std::filesystem::path& file, std::string_view what = "file");

// Throws InputError "<dir>: no such folder", "<dir>: is a file, not a
// <what>", "<dir>: the folder is empty" or "<dir>: cannot read (<reason>)".
void check_input_folder(const std::filesystem::path& dir, std::string_view what = "folder");

// Creates `dir` and its parents if needed and checks that files can be made
// in it. `label` starts the messages, e.g. "--out /proc/x": "<label>:
// cannot create the folder (<reason>)", "<label>: cannot write in the folder
// (<reason>)".
void create_output_folder(const std::filesystem::path& dir, const std::string& label);

// The SHA-256 of a file's content as 64 hex digits (what sha256sum prints).
// Throws InputError as check_input_file does, or naming the read that failed.
std::string sha256_of_file(const std::filesystem::path& file);
// The same of text in memory.
std::string sha256_of_text(std::string_view text);

// Writes `content` to `file` atomically, creating parent folders. Throws
// InputError naming the file and the reason when it cannot.
void write_file_atomic(const std::filesystem::path& file, std::string_view content);

}  // namespace lavender::io
