// The subcommands of the `lavender` program. Each takes its arguments (after
// the subcommand's name) and returns the exit status; bad input is thrown as
// InputError and becomes exit status 2 in main().
#pragma once

#include <string>
#include <vector>

namespace lavender::app {

using Argv = std::vector<std::string>;

struct Command {
  const char* name;
  const char* summary;
  int (*run)(const Argv& argv);
};

// The table of subcommands, in the order `lavender --help` lists them.
const std::vector<Command>& commands();

int cmd_run(const Argv& argv);
int cmd_replay(const Argv& argv);
int cmd_export_bag(const Argv& argv);
int cmd_regress(const Argv& argv);
int cmd_compare(const Argv& argv);
int cmd_merge(const Argv& argv);
int cmd_report(const Argv& argv);
int cmd_render(const Argv& argv);
int cmd_train(const Argv& argv);
int cmd_eval_seg(const Argv& argv);
int cmd_dataset(const Argv& argv);
int cmd_field(const Argv& argv);

}  // namespace lavender::app
