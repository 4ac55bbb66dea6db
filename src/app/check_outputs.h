// The files `run`, `merge`, `regress` and `compare` write beside what they
// print, for CI: --json FILE (the report as data) and --junit FILE (JUnit
// XML, lavender/evaluation/junit.h).
#pragma once

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "args.h"
#include "lavender/evaluation/junit.h"

namespace lavender::app {

inline constexpr const char* kJunitHelp = "also write the verdicts as JUnit XML (docs/evaluation.md#junit-xml) to FILE";
inline constexpr const char* kHtmlHelp = "also write the report as one self-contained HTML page, what changed highlighted, to FILE";

// A tolerance option's value: finite and >= 0, and <= max when given (a
// fraction: 1); `fallback` when the option is absent. InputError otherwise.
double tolerance(const Args& args, const std::string& name, double fallback,
                 double max = std::numeric_limits<double>::infinity());

// --html FILE's file, when given, its folder made if missing.
std::optional<std::filesystem::path> html_option(const Args& args);

// The report to --json FILE, when given (its folder made if missing).
void write_json_option(const Args& args, const nlohmann::json& report);

// The suites to --junit FILE, when given, named `name`.
void write_junit_option(const Args& args, const std::vector<evaluation::JunitSuite>& suites, const std::string& name);

// The end of a command that judges results: --json and --junit written,
// `text` printed; the exit status: 1 when `failed`, else 0.
int finish_check(const Args& args, const std::string& text, const nlohmann::json& report,
                 const std::vector<evaluation::JunitSuite>& suites, const std::string& name, bool failed);

}  // namespace lavender::app
