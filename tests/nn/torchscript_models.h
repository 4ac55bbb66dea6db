// TorchScript models for the torchscript segmenter's tests, made in C++
// (torch::jit::Module::define), no Python: small contract probes, and the
// colour baseline written as a TorchScript module.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <torch/script.h>

#include "lavender/perception/params.h"

namespace lavender::nn::testing {

// A module whose forward is `source` (TorchScript: "def forward(self, x): ..."),
// saved as `dir / name`.
inline std::filesystem::path save_model(const std::filesystem::path& dir, const std::string& name,
                                        const std::string& source) {
  torch::jit::Module m("m");
  m.define(source);
  const std::filesystem::path file = dir / name;
  m.save(file.string());
  return file;
}

// A double as TorchScript reads it back, to the bit.
inline std::string literal(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  std::string s = text;
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

inline std::string hue_in(const std::vector<double>& range) {
  const std::string lo = "(h >= " + literal(range[0]) + ")", hi = "(h <= " + literal(range[1]) + ")";
  return range[0] <= range[1] ? "(" + lo + " & " + hi + ")" : "(" + lo + " | " + hi + ")";
}

// perception::ColourSegmenter (colour_segmenter.cc) as TorchScript, for the
// input contract's defaults (rgb, mean 0, std 1: x = float32(v / 255)): the
// bytes back by rounding x * 255, then the same doubles in the same order
// (is_crop_colour), then the opening (opening_px odd) as a min then a max
// filter whose borders never win, as OpenCV's; two class logits out.
inline std::string colour_model_source(const perception::ColourParams& p) {
  std::string s =
      "def forward(self, x):\n"
      "    rgb = torch.round(x.double() * 255.0) / 255.0\n"
      "    r = rgb[:, 0:1]\n"
      "    g = rgb[:, 1:2]\n"
      "    b = rgb[:, 2:3]\n"
      "    mx = torch.maximum(torch.maximum(r, g), b)\n"
      "    mn = torch.minimum(torch.minimum(r, g), b)\n"
      "    chroma = mx - mn\n"
      "    s = torch.where(mx > 0.0, chroma / torch.where(mx > 0.0, mx, torch.ones_like(mx)), torch.zeros_like(mx))\n"
      "    c = torch.where(chroma > 0.0, chroma, torch.ones_like(chroma))\n"
      "    h = torch.where(mx == r, 60.0 * torch.fmod((g - b) / c + 6.0, 6.0),\n"
      "                    torch.where(mx == g, 60.0 * ((b - r) / c + 2.0), 60.0 * ((r - g) / c + 4.0)))\n"
      "    flower = " + hue_in(p.flower_hue_deg) + " & (s >= " + literal(p.flower_min_saturation) + ")\n"
      "    foliage = " + hue_in(p.foliage_hue_deg) + " & (s >= " + literal(p.foliage_saturation[0]) +
      ") & (s <= " + literal(p.foliage_saturation[1]) + ")\n"
      "    crop = (mx >= " + literal(p.min_value) + ") & (chroma > 0.0) & (flower | foliage)\n"
      "    m = crop.float()\n";
  if (p.opening_px > 1) {
    const std::string k = std::to_string(p.opening_px), pad = std::to_string(p.opening_px / 2);
    s += "    m = -torch.max_pool2d(-m, [" + k + ", " + k + "], [1, 1], [" + pad + ", " + pad + "])\n"
         "    m = torch.max_pool2d(m, [" + k + ", " + k + "], [1, 1], [" + pad + ", " + pad + "])\n";
  }
  return s + "    return torch.cat([1.0 - m, m], 1)\n";
}

}  // namespace lavender::nn::testing
