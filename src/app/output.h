// The output rule every command that writes a folder follows
// (lavender/io/output_folder.h), from its command line.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "args.h"
#include "lavender/io/output_folder.h"

namespace lavender::app {

inline constexpr const char* kReplaceHelp = "replace what the output folder holds (without it, a folder that holds anything is refused)";

// --replace (and, where the command has it, --resume) as the rule; both at
// once are refused.
io::OutputRule output_rule(const Args& args, std::string label, bool can_resume = false);

// ["lavender", "run", ...]: a command line as results record it.
nlohmann::json command_line(const std::string& command, const std::vector<std::string>& argv);

}  // namespace lavender::app
