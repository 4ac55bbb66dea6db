// lavender: the command-line program. Dispatches to a subcommand and turns
// errors into exit statuses (2 for bad input, 1 for anything else).
#include <exception>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "lavender/common/error.h"

namespace lavender::app {

const std::vector<Command>& commands() {
  static const std::vector<Command> table = {
      {"run", "closed-loop runs of a scenario: tables, plots, trajectories", cmd_run},
      {"field", "generate a field from a world spec: field.json and a top view", cmd_field},
      {"replay", "run segmentation and the controller on recorded frames or a ROS bag", cmd_replay},
      {"export-bag", "write a ROS bag's camera frames as a replay folder", cmd_export_bag},
      {"merge", "join the folders of a sharded run (run --shard K/N) into one result", cmd_merge},
      {"regress", "compare results with a baseline; exit 1 when they regressed", cmd_regress},
      {"compare", "compare a candidate's results with a base's, run by run; exit 1 when a threshold failed", cmd_compare},
      {"report", "make a results folder's report.html again (one self-contained page)", cmd_report},
      {"render", "render one RGB-D frame with exact labels at a pose in a field", cmd_render},
      {"train", "train the segmentation network on a dataset folder", cmd_train},
      {"eval-seg", "score a segmentation model on a dataset folder", cmd_eval_seg},
      {"dataset", "render a labelled segmentation dataset from worlds", cmd_dataset},
  };
  return table;
}

namespace {

void print_usage(std::ostream& out) {
  out << "usage: lavender COMMAND [arguments] [options]\n\ncommands:\n";
  for (const auto& c : commands()) out << "  " << c.name << std::string(12 - std::string(c.name).size(), ' ') << c.summary << "\n";
  out << "\n'lavender COMMAND --help' describes one command.\n";
}

}  // namespace
}  // namespace lavender::app

int main(int argc, char** argv) {
  using namespace lavender;
  if (argc < 2) {
    app::print_usage(std::cerr);
    return kExitBadInput;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    app::print_usage(std::cout);
    return kExitOk;
  }
  if (name == "--version") {
    std::cout << "lavender " << LAVENDER_VERSION << "\n";
    return kExitOk;
  }
  try {
    for (const auto& c : app::commands()) {
      if (name == c.name) return c.run(app::Argv(argv + 2, argv + argc));
    }
    std::cerr << "lavender: unknown command '" << name << "'\n";
    app::print_usage(std::cerr);
    return kExitBadInput;
  } catch (const InputError& e) {
    std::cerr << "lavender: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the user gave that the system refused (permissions, a file where
    // a folder should be...): bad input, named with the system's reason.
    std::cerr << "lavender: " << e.path1().string() << ": " << e.code().message() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "lavender: internal error: " << e.what() << "\n";
    return kExitFailure;
  }
}
