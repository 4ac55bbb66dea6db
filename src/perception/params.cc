#include "lavender/perception/params.h"

namespace lavender::perception {

void TorchScriptParams::validate(const config::Checker& c) const {
  // The same sizes as perception.width / height, or 0 for theirs.
  if (width != 0 && width < 8) c.fail("width", "must be 0 (perception.width) or 8 to 4096", width);
  if (height != 0 && height < 8) c.fail("height", "must be 0 (perception.height) or 8 to 4096", height);
  for (double s : std) {
    if (!(s > 0)) c.fail("std", "must hold 3 numbers > 0 (the input is divided by them)", std);
  }
}

void PerceptionParams::validate(const config::Checker& c) const {
  if (segmenter == "external" && (!external || external->command.empty())) {
    c.fail("external.command", "must name the program to run, a list (program and arguments), when perception.segmenter is external",
           external ? external->command : std::vector<std::string>{});
  }
  if (external) {
    for (const std::string& input : external->inputs) {
      if (input != "rgb" && input != "depth" && input != "labels") {
        c.fail("external.inputs", "a segmenter gets some of rgb, depth, labels", external->inputs);
      }
    }
    if (external->keep != "worker") c.fail("external.keep", "must be worker: a segmenter's process is kept per worker", external->keep);
  }
  if (segmenter == "torchscript" && (!torchscript || torchscript->model.empty())) {
    c.fail("torchscript.model", "must name a TorchScript model file when perception.segmenter is torchscript",
           std::string());
  }
}

}  // namespace lavender::perception
