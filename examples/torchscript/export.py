"""A PyTorch segmentation model exported as TorchScript for `perception.segmenter: torchscript`.

Run:  /usr/bin/python3 examples/torchscript/export.py [--out FILE] [--model tiny|lraspp] [--size W H]
Writes FILE (default lavender_tiny.pt) with torch.jit.script and prints the
perception.torchscript keys that match it (docs/torchscript.md). The models
are untrained: this shows the export and the contract, not a segmenter;
train yours in PyTorch and export it the same way.

  tiny    a three-layer conv net, two class logits at the input's size (torch only)
  lraspp  torchvision's lraspp_mobilenet_v3_large, 2 classes, ImageNet's
          normalisation; it returns {"out": logits}, which lavender reads

Needs Debian's python3-torch (and python3-torchvision for lraspp). Without
torch it says so and exits with --skip-status (default 0): nothing to do.
"""

import argparse
import os
import sys


def tiny_model(torch):
    class Tiny(torch.nn.Module):
        """(1, 3, H, W) normalised RGB in, (1, 2, H, W) logits out: class 1 is crop."""

        def __init__(self):
            super().__init__()
            self.body = torch.nn.Sequential(
                torch.nn.Conv2d(3, 8, 3, padding=1), torch.nn.ReLU(),
                torch.nn.Conv2d(8, 8, 3, padding=1), torch.nn.ReLU(),
                torch.nn.Conv2d(8, 2, 1))

        def forward(self, x):
            return self.body(x)

    torch.manual_seed(0)
    return Tiny(), {"mean": [0.0, 0.0, 0.0], "std": [1.0, 1.0, 1.0]}


def lraspp_model(torch):
    from torchvision.models.segmentation import lraspp_mobilenet_v3_large
    model = lraspp_mobilenet_v3_large(weights=None, weights_backbone=None, num_classes=2)
    return model, {"mean": [0.485, 0.456, 0.406], "std": [0.229, 0.224, 0.225]}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="lavender_tiny.pt", help="the TorchScript file to write")
    parser.add_argument("--model", choices=["tiny", "lraspp"], default="tiny")
    parser.add_argument("--size", nargs=2, type=int, default=[224, 224], metavar=("W", "H"),
                        help="the input size it is checked at (perception.torchscript.width, height)")
    parser.add_argument("--skip-status", type=int, default=0,
                        help="exit status when torch is not installed (CTest's skip: 77)")
    args = parser.parse_args()
    try:
        import torch
    except ImportError:
        print("export.py: python3-torch is not installed (sudo apt install python3-torch): nothing exported, skipped",
              file=sys.stderr)
        return args.skip_status
    try:
        model, norm = tiny_model(torch) if args.model == "tiny" else lraspp_model(torch)
    except ImportError:
        print("export.py: --model lraspp needs torchvision (sudo apt install python3-torchvision): skipped",
              file=sys.stderr)
        return args.skip_status
    model.eval()
    scripted = torch.jit.script(model)
    scripted.save(args.out)

    # The contract lavender checks before any run: a float32 (1, 3, H, W) in,
    # a (1, C, H, W) tensor (or a dict with one under "out") out.
    width, height = args.size
    with torch.no_grad():
        out = torch.jit.load(args.out)(torch.zeros(1, 3, height, width))
    if isinstance(out, dict):
        out = out["out"]
    print(f"wrote {args.out}: input (1, 3, {height}, {width}) float32, output {tuple(out.shape)} {out.dtype}",
          file=sys.stderr)

    model_path = os.path.abspath(args.out)
    print("perception:")
    print("  segmenter: torchscript")
    print("  torchscript:")
    print(f"    model: {model_path}")
    print(f"    width: {width}")
    print(f"    height: {height}")
    print(f"    mean: {norm['mean']}")
    print(f"    std: {norm['std']}")
    print("    channels: rgb")
    print("    output: logits")
    print("    crop_class: 1")
    print()
    print("# or on the command line:")
    sets = [("segmenter", "torchscript"), ("torchscript.model", model_path),
            ("torchscript.width", width), ("torchscript.height", height),
            ("torchscript.mean", "[" + ",".join(str(v) for v in norm["mean"]) + "]"),
            ("torchscript.std", "[" + ",".join(str(v) for v in norm["std"]) + "]")]
    print("# lavender run smoke " + " ".join(f"--set perception.{k}={v}" for k, v in sets))
    return 0


if __name__ == "__main__":
    sys.exit(main())
