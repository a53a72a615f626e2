#pragma once
/// @file
/// Triangle meshes from files (STL ASCII and binary, OBJ, PLY, DAE and the other formats of assimp)
/// and to files (STL, OBJ, PLY), with the checks and repairs a user's mesh needs before it is used
/// as an object or an obstacle (docs/formats.md, "Mesh files").
///
/// Reading: every triangle of every mesh of the file, placed by the file's node transforms, grouped
/// into named parts (a part is one mesh name of the file: OBJ `o`/`g`, a DAE node, an STL `solid`;
/// parts of the same name are merged; an unnamed part is named after the file stem). Then, in this
/// order: vertices at the same position are welded (STL repeats them per triangle); triangles with a
/// repeated vertex or an area below 1e-12 of the squared extent are dropped (a stated repair);
/// the size is checked against [min_extent, max_extent] after the unit scale, naming the units;
/// with `require_closed`, every part must be closed and consistently oriented (each edge shared by
/// two triangles in opposite directions), and each shell of a part (its triangles connected
/// through shared edges) with inward normals is turned inside out (a stated repair): a shell must
/// enclose a positive volume, or a negative one when it lies inside an odd number of the part's
/// other shells (a cavity). assimp stays in the .cpp file.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "garrt/shape/shape.hpp"

namespace garrt::shape {

/// A named part of a mesh file.
struct MeshPart {
  std::string name;
  TriangleMesh mesh;
};

/// How read_mesh_file() turns file coordinates into metres in the caller's frame.
struct MeshReadOptions {
  double scale = 1.0;  ///< metres per file unit (1 m, 0.01 cm, 0.001 mm)
  /// Applied after the scale: the caller's frame from the scaled file frame (frame_T_file).
  Eigen::Isometry3d frame_T_file = Eigen::Isometry3d::Identity();
  bool require_closed = false;  ///< every part closed and consistently oriented (objects to grasp)
  double min_extent = 1e-3;     ///< m: smallest allowed largest side of the bounding box
  double max_extent = 10.0;     ///< m: largest allowed largest side of the bounding box
  std::string units = "m";      ///< the unit's name, for messages
  double factor = 1.0;          ///< the caller's extra scale factor (already in `scale`), for messages
  /// Bytes read at most from a path that is not a regular file (a pipe, FIFO or device), which is
  /// read into memory once (see read_mesh_file()).
  std::size_t max_stream_bytes = std::size_t{1} << 30;
};

/// A mesh read from a file: its parts and the repairs made ("dropped 3 degenerate triangles").
struct LoadedMesh {
  std::vector<MeshPart> parts;
  std::vector<std::string> repairs;
  /// All parts in one mesh (parts in order).
  TriangleMesh combined() const;
};

/// Metres per unit for "m", "cm", "mm"; 0 for anything else.
double length_unit_scale(const std::string& units);

/// Reads a mesh file (see the file comment). A path that is not a regular file once its links are
/// followed (a FIFO, a pipe such as bash's `<(cat mug.stl)`, /dev/stdin) is read once into memory,
/// at most `max_stream_bytes`, and its format is taken from its extension, else from its content; a
/// regular file is read by name (an OBJ's .mtl beside it is found).
/// @throws IoError "<file>: does not exist" / cannot be read; ParseError "<file>: <what>" for a file
///         that is not a mesh, has no triangles, only degenerate ones, an absurd size for the units
///         ("<file>: mesh is 120 m across in units 'm' (allowed 0.001 to 10 m): are its units mm?
///         set units: mm"), (require_closed) a part that is not closed, or a pipe longer than
///         `max_stream_bytes` or of a format its content does not give away (the message says to
///         name it with the format's extension).
LoadedMesh read_mesh_file(const std::filesystem::path& path, const MeshReadOptions& options = {});

/// Welds vertices at identical positions, then drops triangles with a repeated vertex or an area
/// below 1e-12 · extent². @returns the number of triangles dropped.
std::size_t weld_and_drop_degenerate(TriangleMesh& mesh);

/// Number of edges not shared by exactly two triangles in opposite directions (0 for a closed mesh).
std::size_t open_edge_count(const TriangleMesh& mesh);

/// Output formats of write_mesh().
enum class MeshFormat { kStlAscii, kStlBinary, kObj, kPly };

/// The format of a file name: .stl (ASCII unless binary_stl), .obj, .ply (ASCII).
/// @throws InvalidArgument for any other extension.
MeshFormat mesh_format_for(const std::filesystem::path& path, bool binary_stl = false);

/// Writes the parts: STL one `solid` per part (binary: all triangles, normals by the right-hand
/// rule), OBJ one `o` per part, PLY all parts as one mesh. Coordinates are written as float32 in
/// every format (text as `%.9g`, which reads back exactly; magnitudes below 1e-12 as 0), so the
/// formats hold the same mesh.
void write_mesh(std::ostream& os, const std::vector<MeshPart>& parts, MeshFormat format);

}  // namespace garrt::shape
