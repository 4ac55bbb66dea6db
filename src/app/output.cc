#include "output.h"

#include "lavender/common/error.h"

namespace lavender::app {

io::OutputRule output_rule(const Args& args, std::string label, bool can_resume) {
  io::OutputRule rule;
  rule.label = std::move(label);
  rule.can_resume = can_resume;
  const bool replace = args.flag(io::kReplaceFlag), resume = can_resume && args.flag("--resume");
  if (replace && resume) throw InputError(std::string(io::kReplaceFlag) + " and --resume: give one of them, not both");
  rule.existing = replace ? io::Existing::kReplace : resume ? io::Existing::kResume : io::Existing::kRefuse;
  return rule;
}

nlohmann::json command_line(const std::string& command, const std::vector<std::string>& argv) {
  nlohmann::json line = nlohmann::json::array({"lavender", command});
  for (const std::string& a : argv) line.push_back(a);
  return line;
}

}  // namespace lavender::app
