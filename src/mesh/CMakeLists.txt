find_package(assimp REQUIRED)
find_package(meshoptimizer REQUIRED)
lavender_module(mesh
  SOURCES mesh.cc ply.cc ply_layout.cc obj_indices.cc model_meshes.cc simplify.cc texture.cc
          mtl_refs.cc gltf_refs.cc model_files.cc
  DEPS Eigen3::Eigen
  PRIVATE_DEPS lavender_common lavender_io assimp::assimp meshoptimizer::meshoptimizer opencv_imgcodecs
               opencv_imgproc nlohmann_json::nlohmann_json)
