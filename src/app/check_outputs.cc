#include "check_outputs.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "lavender/common/error.h"
#include "lavender/io/files.h"

namespace lavender::app {

namespace {

// The file of option `name`, when given, its folder made if missing.
std::optional<std::filesystem::path> output_file(const Args& args, const char* name) {
  const auto file = args.value(name);
  if (!file) return std::nullopt;
  const std::filesystem::path path = *file;
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  return path;
}

}  // namespace

double tolerance(const Args& args, const std::string& name, double fallback, double max) {
  const double v = args.double_value_or(name, fallback);
  if (!std::isfinite(v) || v < 0 || v > max) {
    char bound[48] = "";
    if (std::isfinite(max)) std::snprintf(bound, sizeof bound, " and <= %g", max);
    throw InputError(name + ": must be a finite number >= 0" + bound + ", got " + *args.value(name));
  }
  return v;
}

std::optional<std::filesystem::path> html_option(const Args& args) { return output_file(args, "--html"); }

void write_json_option(const Args& args, const nlohmann::json& report) {
  if (const auto path = output_file(args, "--json")) io::write_file_atomic(*path, report.dump(2) + "\n");
}

void write_junit_option(const Args& args, const std::vector<evaluation::JunitSuite>& suites, const std::string& name) {
  if (const auto file = args.value("--junit")) evaluation::write_junit(*file, suites, name);
}

int finish_check(const Args& args, const std::string& text, const nlohmann::json& report,
                 const std::vector<evaluation::JunitSuite>& suites, const std::string& name, bool failed) {
  write_json_option(args, report);
  write_junit_option(args, suites, name);
  std::cout << text;
  std::cout.flush();
  return failed ? kExitFailure : kExitOk;
}

}  // namespace lavender::app
