find_package(assimp REQUIRED)
lavender_module(mesh
  SOURCES mesh.cc ply.cc ply_layout.cc obj_indices.cc model_meshes.cc
  DEPS Eigen3::Eigen
  PRIVATE_DEPS lavender_common lavender_io assimp::assimp)
