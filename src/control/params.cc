#include "lavender/control/params.h"

namespace lavender::control {

void ControllerParams::validate(const config::Checker& c) const {
  if (mode == "external" && (!external || external->command.empty())) {
    c.fail("external.command", "must name the program to run, a list (program and arguments), when controller.mode is external",
           external ? external->command : std::vector<std::string>{});
  }
}

}  // namespace lavender::control
