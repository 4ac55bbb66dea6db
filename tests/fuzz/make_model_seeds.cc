// make_model_seeds DIR: writes the model target's seed corpus: archives with
// the header SegmentationModel::save writes (src/nn/model.cc: format, arch,
// low_stride) but no weights, so that the seeds stay a few hundred bytes
// (a whole model is megabytes). Built on demand only: `cmake --build
// build-fuzz --target make_model_seeds`.
#include <filesystem>
#include <string>

#include <torch/torch.h>

namespace {

void write_header(const std::filesystem::path& file, const std::string& format, const std::string& arch,
                  std::int64_t low_stride) {
  torch::serialize::OutputArchive archive;
  archive.write("format", c10::IValue(format));
  archive.write("arch", c10::IValue(arch));
  archive.write("low_stride", c10::IValue(low_stride));
  archive.save_to(file.string());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const std::filesystem::path dir = argv[1];
  std::filesystem::create_directories(dir);
  write_header(dir / "small_4_header.pt", "lavender-segmentation-v1", "small", 4);
  write_header(dir / "large_8_header.pt", "lavender-segmentation-v1", "large", 8);
  write_header(dir / "bad_stride_header.pt", "lavender-segmentation-v1", "small", 16);
  write_header(dir / "other_format.pt", "something-else", "small", 4);
  // A tensor under a weight's name, as the weights would be stored.
  torch::serialize::OutputArchive archive;
  archive.write("format", c10::IValue(std::string("lavender-segmentation-v1")));
  archive.write("arch", c10::IValue(std::string("small")));
  archive.write("low_stride", c10::IValue(std::int64_t{4}));
  archive.write("classifier.weight", torch::zeros({1, 2}));
  archive.save_to((dir / "one_tensor.pt").string());
  return 0;
}
