
add_subdirectory(meshgen)
