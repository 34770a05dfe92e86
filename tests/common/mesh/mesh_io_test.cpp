#include "mesh/mesh_io.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <random>
#include <sstream>
#include <string>

namespace comap::mesh {
namespace mesh_io_test {

Mesh random_mesh(std::size_t vertices, std::size_t triangles, bool normals, bool colours,
                 unsigned seed = 3) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> coordinate(-50.0f, 50.0f);
  std::uniform_int_distribution<std::uint32_t> index(0, static_cast<std::uint32_t>(vertices - 1));
  std::uniform_int_distribution<int> byte(0, 255);
  Mesh mesh;
  for (std::size_t i = 0; i < vertices; ++i) {
    mesh.vertices.emplace_back(coordinate(rng), coordinate(rng), coordinate(rng) * 1e-3f);
    if (normals) mesh.normals.push_back(Eigen::Vector3f::Random().normalized());
    if (colours)
      mesh.colours.push_back({static_cast<std::uint8_t>(byte(rng)),
                              static_cast<std::uint8_t>(byte(rng)),
                              static_cast<std::uint8_t>(byte(rng))});
  }
  for (std::size_t i = 0; i < triangles; ++i)
    mesh.triangles.push_back({index(rng), index(rng), index(rng)});
  return mesh;
}

void expect_identical(const Mesh& a, const Mesh& b) {
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i) ASSERT_EQ(a.vertices[i], b.vertices[i]);
  ASSERT_EQ(a.normals.size(), b.normals.size());
  for (std::size_t i = 0; i < a.normals.size(); ++i) ASSERT_EQ(a.normals[i], b.normals[i]);
  EXPECT_EQ(a.colours, b.colours);
  EXPECT_EQ(a.triangles, b.triangles);
}

Mesh round_trip(const Mesh& mesh, PlyFormat format) {
  std::stringstream buffer;
  write_ply(buffer, mesh, format);
  return read_ply(buffer, "round trip");
}

std::string error_of(const std::string& text, const std::string& name = "test.ply") {
  std::istringstream in(text);
  try {
    read_ply(in, name);
  } catch (const MeshIoError& e) {
    return e.what();
  }
  return "no error";
}

TEST(MeshIo, PlyRoundTripsExactlyInBothEncodings) {
  for (bool normals : {false, true})
    for (bool colours : {false, true}) {
      const Mesh mesh = random_mesh(500, 900, normals, colours);
      expect_identical(mesh, round_trip(mesh, PlyFormat::kBinaryLittleEndian));
      expect_identical(mesh, round_trip(mesh, PlyFormat::kAscii));
    }
  const Mesh empty;
  expect_identical(empty, round_trip(empty, PlyFormat::kAscii));
  expect_identical(empty, round_trip(empty, PlyFormat::kBinaryLittleEndian));
}

TEST(MeshIo, BinaryPlyHasTheExpectedLayout) {
  Mesh mesh;
  mesh.vertices = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
  mesh.triangles = {{0, 1, 2}};
  std::stringstream buffer;
  write_ply(buffer, mesh, PlyFormat::kBinaryLittleEndian);
  const std::string text = buffer.str();
  const std::string header =
      "ply\nformat binary_little_endian 1.0\ncomment written by comap\nelement vertex 3\n"
      "property float x\nproperty float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  ASSERT_EQ(text.substr(0, header.size()), header);
  EXPECT_EQ(text.size(), header.size() + 3 * 12 + 1 + 12);
  EXPECT_EQ(text[header.size() + 36], 3);  // corner count of the face
}

// Files as MeshLab and CloudCompare write them: doubles, extra properties, quads, comments,
// other elements, uint indices, CRLF line ends, big-endian binary.
TEST(MeshIo, ReadsForeignPlyFiles) {
  const std::string meshlab =
      "ply\r\nformat ascii 1.0\r\ncomment VCGLIB generated\r\nobj_info x\r\n"
      "element vertex 4\r\nproperty double x\r\nproperty double y\r\nproperty double z\r\n"
      "property float quality\r\nproperty uchar red\r\nproperty uchar green\r\n"
      "property uchar blue\r\nproperty uchar alpha\r\n"
      "element face 1\r\nproperty uchar flags\r\nproperty list uchar uint vertex_indices\r\n"
      "property list uchar float texcoord\r\nelement edge 1\r\nproperty int vertex1\r\n"
      "property int vertex2\r\nend_header\r\n"
      "0 0 0 0.5 255 0 0 255\r\n1 0 0 0.5 0 255 0 255\r\n1 1 0 0.5 0 0 255 255\r\n"
      "0 1 0 0.5 9 9 9 255\r\n0 4 0 1 2 3 2 0.5 0.5\r\n0 1\r\n";
  std::istringstream in(meshlab);
  const Mesh mesh = read_ply(in, "meshlab.ply");
  ASSERT_EQ(mesh.vertices.size(), 4u);
  EXPECT_TRUE(mesh.normals.empty());
  ASSERT_EQ(mesh.colours.size(), 4u);
  EXPECT_EQ(mesh.colours[1], (std::array<std::uint8_t, 3>{0, 255, 0}));
  ASSERT_EQ(mesh.triangles.size(), 2u);  // the quad as a fan
  EXPECT_EQ(mesh.triangles[0], (std::array<std::uint32_t, 3>{0, 1, 2}));
  EXPECT_EQ(mesh.triangles[1], (std::array<std::uint32_t, 3>{0, 2, 3}));
  EXPECT_EQ(mesh.vertices[2], Eigen::Vector3f(1, 1, 0));

  // Big-endian binary with float colours and normals, vertex_index, int16 counts.
  std::string big =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nproperty float nx\nproperty float ny\n"
      "property float nz\nproperty float red\nproperty float green\nproperty float blue\n"
      "element face 1\nproperty list short int vertex_index\nend_header\n";
  auto put_float = [&](float f) {
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    for (int s = 24; s >= 0; s -= 8) big.push_back(static_cast<char>((u >> s) & 0xff));
  };
  for (int v = 0; v < 3; ++v) {
    put_float(static_cast<float>(v));
    put_float(2.0f);
    put_float(-1.5f);
    put_float(0.0f);
    put_float(0.0f);
    put_float(1.0f);
    put_float(1.0f);
    put_float(0.5f);
    put_float(0.0f);
  }
  big += std::string("\x00\x03", 2);
  for (int i : {2, 1, 0}) {
    big += std::string("\x00\x00\x00", 3);
    big.push_back(static_cast<char>(i));
  }
  std::istringstream big_in(big);
  const Mesh b = read_ply(big_in, "big.ply");
  ASSERT_EQ(b.vertices.size(), 3u);
  EXPECT_EQ(b.vertices[1], Eigen::Vector3f(1.0f, 2.0f, -1.5f));
  ASSERT_EQ(b.normals.size(), 3u);
  EXPECT_EQ(b.normals[0], Eigen::Vector3f(0, 0, 1));
  EXPECT_EQ(b.colours[0], (std::array<std::uint8_t, 3>{255, 128, 0}));
  ASSERT_EQ(b.triangles.size(), 1u);
  EXPECT_EQ(b.triangles[0], (std::array<std::uint32_t, 3>{2, 1, 0}));
}

TEST(MeshIo, ErrorsNameTheFileAndTheProblem) {
  EXPECT_EQ(error_of(""), "test.ply: empty file, expected a PLY header");
  EXPECT_EQ(error_of("plx\n"), "test.ply: header line 1: not a PLY file (first line is not 'ply')");
  EXPECT_EQ(error_of("ply\nformat binary_middle_endian 1.0\n"),
            "test.ply: header line 2: unknown format 'binary_middle_endian'");
  EXPECT_EQ(error_of("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"),
            "test.ply: header has no end_header line (file truncated?)");
  EXPECT_EQ(error_of("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n"),
            "test.ply: vertex element lacks one of the properties x, y, z");
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  EXPECT_EQ(error_of(header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"),
            "test.ply: face 0 references vertex 7 but there are 3 vertices");
  EXPECT_EQ(error_of(header + "0 0 0\n1 x 0\n"), "test.ply: line 11: bad number 'x' in vertex 1");
  EXPECT_EQ(error_of(header + "0 0 0\n1 0 0\n0 1 0\n"),
            "test.ply: element 'face' claims 1 items but only 0 bytes of data follow");
  EXPECT_EQ(error_of(header + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n"),
            "test.ply: unexpected end of file in face 0 (file truncated or element count wrong)");
  EXPECT_EQ(error_of("ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\n"
                     "property float y\nproperty float z\nend_header\n1 2 3\n"),
            "test.ply: element 'vertex' claims 99999999999 items but only 6 bytes of data "
            "follow");

  // Truncated binary.
  std::stringstream buffer;
  write_ply(buffer, random_mesh(10, 10, true, true), PlyFormat::kBinaryLittleEndian);
  std::string cut = buffer.str();
  cut.resize(cut.size() - 5);
  EXPECT_EQ(error_of(cut, "cut.ply"),
            "cut.ply: unexpected end of data in face 9 (file truncated or element count wrong)");

  // Files.
  try {
    read_ply_file("/nonexistent/dir/mesh.ply");
    FAIL();
  } catch (const MeshIoError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/dir/mesh.ply: cannot open", 0), 0u);
  }
  EXPECT_THROW(write_ply_file("/nonexistent/dir/mesh.ply", Mesh{}), MeshIoError);

  // Writers refuse inconsistent meshes.
  Mesh bad = random_mesh(5, 5, true, false);
  bad.normals.pop_back();
  std::stringstream sink;
  EXPECT_THROW(write_ply(sink, bad, PlyFormat::kAscii), MeshIoError);
  bad = random_mesh(5, 5, false, false);
  bad.triangles[2][1] = 5;
  EXPECT_THROW(write_obj(sink, bad), MeshIoError);
  EXPECT_FALSE(bad.is_consistent());
}

TEST(MeshIo, ObjHasVerticesNormalsColoursAndOneBasedFaces) {
  Mesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0.5f}};
  mesh.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  mesh.colours = {{255, 0, 0}, {0, 255, 0}, {0, 0, 51}};
  mesh.triangles = {{0, 1, 2}};
  std::stringstream out;
  write_obj(out, mesh);
  EXPECT_EQ(out.str(),
            "# written by comap\nv 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0.5 0 0 0.2\n"
            "vn 0 0 1\nvn 0 0 1\nvn 0 0 1\nf 1//1 2//2 3//3\n");
  mesh.normals.clear();
  mesh.colours.clear();
  std::stringstream plain;
  write_obj(plain, mesh);
  EXPECT_EQ(plain.str(), "# written by comap\nv 0 0 0\nv 1 0 0\nv 0 1 0.5\nf 1 2 3\n");
}

TEST(MeshIo, FilesRoundTrip) {
  const Mesh mesh = random_mesh(2000, 3000, true, true, 9);
  const std::string base = ::testing::TempDir() + "/comap_mesh_io_test";
  write_ply_file(base + ".ply", mesh);
  expect_identical(mesh, read_ply_file(base + ".ply"));
  write_ply_file(base + "_ascii.ply", mesh, PlyFormat::kAscii);
  expect_identical(mesh, read_ply_file(base + "_ascii.ply"));
  write_obj_file(base + ".obj", mesh);
  std::remove((base + ".ply").c_str());
  std::remove((base + "_ascii.ply").c_str());
  std::remove((base + ".obj").c_str());
}

}  // namespace mesh_io_test
}  // namespace comap::mesh
