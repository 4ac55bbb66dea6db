// The files an OBJ model names, read before assimp sees it: assimp skips a
// missing material library or image without a word, and the model would
// load untextured. One reader per file kind; each takes the file's bytes
// and never touches the file system (check_model_files does).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace lavender::mesh {

// The material libraries of an OBJ's `mtllib` lines, relative to its folder.
// As assimp 5.2 reads them: the rest of the line is one file name, spaces
// and all (a second library on the line is no second file).
std::vector<std::string> read_obj_material_libraries(std::string_view obj);

struct MtlImage {
  std::string keyword;  // map_Kd, map_d, bump, ...
  std::string file;     // relative to the OBJ's folder; trailing blanks dropped
  int line = 0;
};

struct MtlMaterial {
  std::string name;
  bool has_diffuse_colour = false;  // a `Kd` line (assimp fills in 0.6 grey where there is none)
};

struct MtlRefs {
  std::vector<MtlMaterial> materials;
  std::vector<MtlImage> images;  // every map_*, bump, norm, disp and refl statement
};

// Reads an MTL file's materials and images. A statement's options are
// skipped as assimp skips them (-o, -s and -t take three numbers, -mm two,
// the others one; an unknown option none); the rest of the line is the file
// name, spaces included. Throws InputError "<name>: MTL line <n>: <keyword>
// names no file" where nothing is left.
MtlRefs read_mtl_refs(std::string_view mtl, const std::string& name);

}  // namespace lavender::mesh
