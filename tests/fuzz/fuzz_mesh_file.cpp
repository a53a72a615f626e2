// Fuzz target: mesh files as objects and obstacles give them (shape::read_mesh_file: assimp, then
// GARRT's checks and repairs). The first byte picks the format (its two low bits: 0 STL, 1 OBJ,
// 2 PLY) and whether the mesh must be closed (bit 2); the rest is the file.
#include "fuzz_driver.hpp"
#include "fuzz_file_readers.hpp"
#include "garrt/shape/mesh_file.hpp"

const std::vector<std::string> garrt::fuzz::kTokens = {
    "solid x\n", "facet normal 0 0 1\n", "outer loop\n", "vertex 0 0 0\n", "vertex 1e308 0 0\n", "endloop\n",
    "endfacet\n", "endsolid x\n", "v 0 0 0\n", "v nan 0 0\n", "f 1 2 3\n", "f 1 1 1\n", "o part\n", "ply\n",
    "format ascii 1.0\n", "element vertex 3\n", "element face 1\n", "end_header\n", "3 0 1 2\n"};

void garrt::fuzz::one_input(std::string_view input) {
  if (input.empty()) return;
  static const char* kExtensions[] = {".stl", ".obj", ".ply"};
  const unsigned char head = static_cast<unsigned char>(input[0]);
  shape::MeshReadOptions o;
  o.require_closed = (head & 4u) != 0;
  try {
    shape::read_mesh_file(write_input(input.substr(1), kExtensions[(head & 3u) % 3]), o);
  } catch (const IoError&) {  // assimp's "cannot be read" for what it does not recognise
  }
}
