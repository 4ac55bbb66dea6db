#include "commands.h"
#include "lavender/common/error.h"
namespace lavender::app {
int cmd_replay(const Argv&) { throw InputError("replay: not built yet"); }
}  // namespace lavender::app
