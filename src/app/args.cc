#include "args.h"

#include <iostream>
#include <sstream>

#include "lavender/common/error.h"

namespace lavender::app {

std::optional<std::string> Args::value(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end() || it->second.empty()) return std::nullopt;
  return it->second.back();
}

std::string Args::value_or(const std::string& name, const std::string& fallback) const {
  return value(name).value_or(fallback);
}

const std::vector<std::string>& Args::values(const std::string& name) const {
  static const std::vector<std::string> kNone;
  const auto it = values_.find(name);
  return it == values_.end() ? kNone : it->second;
}

int Args::int_value_or(const std::string& name, int fallback) const {
  const auto v = value(name);
  if (!v) return fallback;
  std::size_t used = 0;
  try {
    const int x = std::stoi(*v, &used);
    if (used == v->size()) return x;
  } catch (const std::exception&) {
  }
  throw InputError(name + ": must be an integer, got " + *v);
}

double Args::double_value_or(const std::string& name, double fallback) const {
  const auto v = value(name);
  if (!v) return fallback;
  std::size_t used = 0;
  try {
    const double x = std::stod(*v, &used);
    if (used == v->size()) return x;
  } catch (const std::exception&) {
  }
  throw InputError(name + ": must be a number, got " + *v);
}

ArgParser::ArgParser(std::string command, std::string summary)
    : command_(std::move(command)), summary_(std::move(summary)) {}

ArgParser& ArgParser::positionals(std::string name, std::string help) {
  positional(std::move(name), std::move(help), true);
  variadic_ = true;
  return *this;
}

ArgParser& ArgParser::positional(std::string name, std::string help, bool required) {
  positionals_.push_back({std::move(name), std::move(help), required});
  return *this;
}
ArgParser& ArgParser::option(std::string name, std::string metavar, std::string help) {
  options_.push_back({std::move(name), std::move(metavar), std::move(help), Spec::kOnce});
  return *this;
}
ArgParser& ArgParser::repeated(std::string name, std::string metavar, std::string help) {
  options_.push_back({std::move(name), std::move(metavar), std::move(help), Spec::kRepeated});
  return *this;
}
ArgParser& ArgParser::flag(std::string name, std::string help) {
  options_.push_back({std::move(name), "", std::move(help), Spec::kFlag});
  return *this;
}

ArgParser& ArgParser::exit_statuses(std::string ok, std::string failure) {
  exit_ok_ = std::move(ok);
  if (!failure.empty()) exit_failure_ = std::move(failure);
  return *this;
}

const ArgParser::Spec* ArgParser::find(const std::string& name) const {
  for (const auto& s : options_) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::string ArgParser::help() const {
  std::ostringstream out;
  out << "usage: lavender " << command_;
  for (const auto& p : positionals_) out << (p.required ? " " : " [") << p.name << (p.required ? "" : "]");
  if (variadic_) out << "...";
  out << " [options]\n\n" << summary_ << "\n";
  if (!positionals_.empty()) out << "\narguments:\n";
  for (const auto& p : positionals_) out << "  " << p.name << "\n      " << p.help << "\n";
  out << "\noptions:\n";
  for (const auto& s : options_) {
    out << "  " << s.name << (s.metavar.empty() ? "" : " " + s.metavar)
        << (s.kind == Spec::kRepeated ? " (repeatable)" : "") << "\n      " << s.help << "\n";
  }
  out << "  --help\n      this text\n";
  out << "\nexit status:\n  0  " << exit_ok_ << "\n  1  " << exit_failure_
      << "\n  2  bad input (a file, a key, an option or a value), named in the message\n";
  return out.str();
}

std::optional<Args> ArgParser::parse(const std::vector<std::string>& argv) const {
  Args args;
  // main() puts "lavender: " before every message: the command's name follows it.
  const std::string& who = command_;
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << help();
      return std::nullopt;
    }
    if (a.size() > 1 && a[0] == '-' && !(a.size() > 1 && (std::isdigit(static_cast<unsigned char>(a[1])) || a[1] == '.'))) {
      std::string name = a;
      std::optional<std::string> inline_value;
      if (const auto eq = a.find('='); eq != std::string::npos && a.rfind("--", 0) == 0) {
        name = a.substr(0, eq);
        inline_value = a.substr(eq + 1);
      }
      const Spec* spec = find(name);
      if (spec == nullptr) throw InputError(who + ": unknown option " + name + " (see --help)");
      if (spec->kind == Spec::kFlag) {
        if (inline_value) throw InputError(who + ": " + name + " takes no value");
        args.flags_[name] = true;
        continue;
      }
      if (!inline_value) {
        if (i + 1 >= argv.size()) throw InputError(who + ": " + name + " needs a value " + spec->metavar);
        inline_value = argv[++i];
      }
      // An empty value would read as "not given" and quietly become the default.
      if (inline_value->empty()) throw InputError(who + ": " + name + ": needs a value " + spec->metavar + ", got an empty one");
      auto& list = args.values_[name];
      if (spec->kind == Spec::kOnce && !list.empty()) {
        throw InputError(who + ": " + name + " given more than once");
      }
      list.push_back(*inline_value);
      continue;
    }
    args.positional_.push_back(a);
  }
  std::size_t required = 0;
  for (const auto& p : positionals_) required += p.required ? 1 : 0;
  if (args.positional_.size() < required) {
    throw InputError(who + ": missing argument " + positionals_[args.positional_.size()].name + " (see --help)");
  }
  if (!variadic_ && args.positional_.size() > positionals_.size()) {
    throw InputError(who + ": unexpected argument " + args.positional_[positionals_.size()]);
  }
  return args;
}

std::vector<std::string> world_spec_sets(const std::vector<std::string>& sets, const std::string& command) {
  for (const std::string& s : sets) {
    if (s.rfind("world.", 0) == 0) {
      throw InputError("--set " + s + ": lavender " + command +
                       " takes the world spec's own keys, without 'world.' (scenarios name them so): --set " + s.substr(6));
    }
  }
  return sets;
}

}  // namespace lavender::app
