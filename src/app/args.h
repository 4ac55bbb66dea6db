// Command-line parsing for the `lavender` subcommands: each subcommand
// declares its options, and anything undeclared is an InputError.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace lavender::app {

class Args {
 public:
  const std::vector<std::string>& positional() const { return positional_; }
  bool flag(const std::string& name) const { return flags_.count(name) != 0; }
  std::optional<std::string> value(const std::string& name) const;
  std::string value_or(const std::string& name, const std::string& fallback) const;
  const std::vector<std::string>& values(const std::string& name) const;  // repeatable options
  // Parses an option's value as a number; InputError naming the option if not.
  int int_value_or(const std::string& name, int fallback) const;
  double double_value_or(const std::string& name, double fallback) const;

 private:
  friend class ArgParser;
  std::vector<std::string> positional_;
  std::map<std::string, std::vector<std::string>> values_;
  std::map<std::string, bool> flags_;
};

class ArgParser {
 public:
  ArgParser(std::string command, std::string summary);
  ArgParser& positional(std::string name, std::string help, bool required = true);
  // One or more positionals after the others, all named `name`.
  ArgParser& positionals(std::string name, std::string help);
  ArgParser& option(std::string name, std::string metavar, std::string help);    // --name VALUE, once
  ArgParser& repeated(std::string name, std::string metavar, std::string help);  // --name VALUE, many
  ArgParser& flag(std::string name, std::string help);                           // --name
  // What exit statuses 0 and 1 mean for this command; --help lists them with
  // 2 (bad input), which is every command's. Without `failure`, 1 is an
  // internal error only.
  ArgParser& exit_statuses(std::string ok, std::string failure = "");
  // Throws InputError on an unknown option, a missing value or a missing
  // positional argument. Returns nullopt after printing help for --help.
  std::optional<Args> parse(const std::vector<std::string>& argv) const;
  std::string help() const;

 private:
  struct Spec {
    std::string name, metavar, help;
    enum Kind { kOnce, kRepeated, kFlag } kind;
  };
  struct Positional {
    std::string name, help;
    bool required;
  };
  const Spec* find(const std::string& name) const;
  std::string command_, summary_;
  std::string exit_ok_ = "done";
  std::string exit_failure_ = "an internal error (a defect, or the system refused something)";
  std::vector<Spec> options_;
  std::vector<Positional> positionals_;
  bool variadic_ = false;  // the last positional takes any number >= 1
};

// The --set values of a command that takes world-spec keys (rows.count=3),
// refusing scenario-style ones (world.rows.count=3) with the form to use.
std::vector<std::string> world_spec_sets(const std::vector<std::string>& sets, const std::string& command);

}  // namespace lavender::app
