#pragma once
// Mesh files: PLY (binary little-endian or ASCII) and Wavefront OBJ out, PLY back in.
//
// The writers emit what MeshLab and CloudCompare open directly: PLY with vertex
// x y z [nx ny nz] [red green blue] (float / uchar) and face `list uchar int
// vertex_indices`; OBJ with `v x y z [r g b]` (colours 0..1, the MeshLab extension), `vn`
// and `f a//a b//b c//c`. The reader takes ASCII and binary (little and big endian) PLY
// with any scalar types, ignores unknown properties and elements, and fans polygons with
// more than three corners into triangles. Every error names the stream (file) and what is
// wrong with it, and is thrown as MeshIoError.
#include <iosfwd>
#include <stdexcept>
#include <string>

#include "mesh/mesh.h"

namespace comap::mesh {

class MeshIoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class PlyFormat { kBinaryLittleEndian, kAscii };

// Streams: `name` is used in error messages only. Writers throw on an inconsistent mesh.
void write_ply(std::ostream& out, const Mesh& mesh, PlyFormat format,
               const std::string& name = "<stream>");
void write_obj(std::ostream& out, const Mesh& mesh, const std::string& name = "<stream>");
Mesh read_ply(std::istream& in, const std::string& name = "<stream>");

// Files (opened in binary mode).
void write_ply_file(const std::string& path, const Mesh& mesh,
                    PlyFormat format = PlyFormat::kBinaryLittleEndian);
void write_obj_file(const std::string& path, const Mesh& mesh);
Mesh read_ply_file(const std::string& path);

}  // namespace comap::mesh
