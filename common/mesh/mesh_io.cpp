#include "mesh/mesh_io.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <istream>
#include <iterator>
#include <ostream>
#include <sstream>
#include <vector>

namespace comap::mesh {
namespace {

[[noreturn]] void fail(const std::string& name, const std::string& what) {
  throw MeshIoError(name + ": " + what);
}

void check_writable(const Mesh& mesh, const std::string& name) {
  if (!mesh.normals.empty() && mesh.normals.size() != mesh.vertices.size())
    fail(name, "mesh has " + std::to_string(mesh.normals.size()) + " normals for " +
                   std::to_string(mesh.vertices.size()) + " vertices");
  if (!mesh.colours.empty() && mesh.colours.size() != mesh.vertices.size())
    fail(name, "mesh has " + std::to_string(mesh.colours.size()) + " colours for " +
                   std::to_string(mesh.vertices.size()) + " vertices");
  const std::size_t n = mesh.vertices.size();
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& t = mesh.triangles[i];
    if (t[0] >= n || t[1] >= n || t[2] >= n)
      fail(name, "triangle " + std::to_string(i) + " references a vertex beyond the " +
                     std::to_string(n) + " vertices");
  }
  if (mesh.vertices.size() > 0x7fffffffu) fail(name, "too many vertices for a PLY int index");
}

bool host_is_little_endian() {
  const std::uint16_t probe = 1;
  unsigned char first;
  std::memcpy(&first, &probe, 1);
  return first == 1;
}

// Appends the little-endian bytes of a 4-byte value.
template <typename T>
void put_le(std::string& buffer, T value) {
  static_assert(sizeof(T) == 4, "4-byte values only");
  char bytes[4];
  std::memcpy(bytes, &value, 4);
  if (!host_is_little_endian()) {
    std::swap(bytes[0], bytes[3]);
    std::swap(bytes[1], bytes[2]);
  }
  buffer.append(bytes, 4);
}

void write_ply_header(std::ostream& out, const Mesh& mesh, PlyFormat format) {
  out << "ply\nformat " << (format == PlyFormat::kAscii ? "ascii" : "binary_little_endian")
      << " 1.0\ncomment written by comap\n"
      << "element vertex " << mesh.vertices.size() << "\n"
      << "property float x\nproperty float y\nproperty float z\n";
  if (!mesh.normals.empty()) out << "property float nx\nproperty float ny\nproperty float nz\n";
  if (!mesh.colours.empty())
    out << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out << "element face " << mesh.triangles.size() << "\n"
      << "property list uchar int vertex_indices\nend_header\n";
}

void check_stream(std::ostream& out, const std::string& name) {
  out.flush();
  if (!out) fail(name, "write failed");
}

// ---- reading --------------------------------------------------------------------------

enum class Type { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

bool parse_type(const std::string& word, Type* type) {
  static const struct {
    const char* name;
    Type type;
  } kTypes[] = {{"char", Type::kInt8},      {"int8", Type::kInt8},       {"uchar", Type::kUint8},
                {"uint8", Type::kUint8},    {"short", Type::kInt16},     {"int16", Type::kInt16},
                {"ushort", Type::kUint16},  {"uint16", Type::kUint16},   {"int", Type::kInt32},
                {"int32", Type::kInt32},    {"uint", Type::kUint32},     {"uint32", Type::kUint32},
                {"float", Type::kFloat32},  {"float32", Type::kFloat32}, {"double", Type::kFloat64},
                {"float64", Type::kFloat64}};
  for (const auto& t : kTypes)
    if (word == t.name) {
      *type = t.type;
      return true;
    }
  return false;
}

std::size_t type_size(Type type) {
  switch (type) {
    case Type::kInt8:
    case Type::kUint8:
      return 1;
    case Type::kInt16:
    case Type::kUint16:
      return 2;
    case Type::kInt32:
    case Type::kUint32:
    case Type::kFloat32:
      return 4;
    case Type::kFloat64:
      return 8;
  }
  return 0;
}

bool is_float(Type type) { return type == Type::kFloat32 || type == Type::kFloat64; }

struct Property {
  std::string name;
  Type type = Type::kFloat32;
  bool is_list = false;
  Type count_type = Type::kUint8;
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

enum class Encoding { kAscii, kLittle, kBig };

// The body of a PLY file after `end_header`, read value by value.
class Body {
 public:
  Body(std::string data, Encoding encoding, std::size_t first_line, const std::string& name)
      : data_(std::move(data)), encoding_(encoding), line_(first_line), name_(name) {}

  // `where` describes the item being read, for error messages.
  // Rejects an element count the remaining data cannot hold (each value takes at least one
  // byte), so that a corrupt header fails cleanly instead of exhausting memory.
  void check_count(const Element& element) {
    if (encoding_ == Encoding::kAscii) skip_space();
    const std::size_t per_item = element.properties.size();
    const std::size_t left = data_.size() - pos_;
    if (per_item > 0 && element.count > left / per_item)
      fail(name_, "element '" + element.name + "' claims " + std::to_string(element.count) +
                      " items but only " + std::to_string(left) + " bytes of data follow");
  }

  double read(Type type, const char* where_element, std::size_t where_index) {
    return encoding_ == Encoding::kAscii ? read_ascii(type, where_element, where_index)
                                         : read_binary(type, where_element, where_index);
  }

 private:
  void skip_space() {
    while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) {
      if (data_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  double read_ascii(Type type, const char* element, std::size_t index) {
    skip_space();
    if (pos_ >= data_.size())
      fail(name_, "unexpected end of file in " + std::string(element) + " " +
                      std::to_string(index) + " (file truncated or element count wrong)");
    const char* begin = data_.c_str() + pos_;
    char* end = nullptr;
    const double value = std::strtod(begin, &end);
    if (end == begin || (*end != '\0' && !std::isspace(static_cast<unsigned char>(*end))))
      fail(name_, "line " + std::to_string(line_) + ": bad number '" +
                      std::string(begin, std::strcspn(begin, " \t\r\n")) + "' in " + element + " " +
                      std::to_string(index));
    if (!is_float(type) && value != std::floor(value))
      fail(name_, "line " + std::to_string(line_) + ": integer property holds '" +
                      std::string(begin, static_cast<const char*>(end)) + "' in " + element + " " +
                      std::to_string(index));
    pos_ = static_cast<std::size_t>(end - data_.c_str());
    return value;
  }

  double read_binary(Type type, const char* element, std::size_t index) {
    const std::size_t size = type_size(type);
    if (pos_ + size > data_.size())
      fail(name_, "unexpected end of data in " + std::string(element) + " " +
                      std::to_string(index) + " (file truncated or element count wrong)");
    unsigned char bytes[8];
    std::memcpy(bytes, data_.data() + pos_, size);
    pos_ += size;
    const bool swap = (encoding_ == Encoding::kLittle) != host_is_little_endian();
    if (swap)
      for (std::size_t i = 0; i < size / 2; ++i) std::swap(bytes[i], bytes[size - 1 - i]);
    switch (type) {
      case Type::kInt8: {
        std::int8_t v;
        std::memcpy(&v, bytes, 1);
        return v;
      }
      case Type::kUint8:
        return bytes[0];
      case Type::kInt16: {
        std::int16_t v;
        std::memcpy(&v, bytes, 2);
        return v;
      }
      case Type::kUint16: {
        std::uint16_t v;
        std::memcpy(&v, bytes, 2);
        return v;
      }
      case Type::kInt32: {
        std::int32_t v;
        std::memcpy(&v, bytes, 4);
        return v;
      }
      case Type::kUint32: {
        std::uint32_t v;
        std::memcpy(&v, bytes, 4);
        return v;
      }
      case Type::kFloat32: {
        float v;
        std::memcpy(&v, bytes, 4);
        return v;
      }
      case Type::kFloat64: {
        double v;
        std::memcpy(&v, bytes, 8);
        return v;
      }
    }
    return 0.0;
  }

  std::string data_;
  Encoding encoding_;
  std::size_t pos_ = 0;
  std::size_t line_;
  const std::string& name_;
};

std::uint8_t to_colour(double value, Type type) {
  const double v = is_float(type) ? value * 255.0 : value;
  if (!(v > 0.0)) return 0;
  if (v >= 255.0) return 255;
  return static_cast<std::uint8_t>(std::lround(v));
}

struct PlyHeader {
  Encoding encoding = Encoding::kAscii;
  std::vector<Element> elements;
  std::size_t lines = 0;  // header lines, end_header included
};

// The header, line by line; every error names the header line.
class HeaderReader {
 public:
  HeaderReader(std::istream& in, const std::string& name) : in_(in), name_(name) {}

  PlyHeader read() {
    if (!next_line()) fail(name_, "empty file, expected a PLY header");
    if (line_ != "ply") error("not a PLY file (first line is not 'ply')");
    bool have_format = false, ended = false;
    while (!ended && next_line()) {
      std::istringstream words(line_);
      std::string keyword;
      words >> keyword;
      if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
      if (keyword == "format") {
        format(words);
        have_format = true;
      } else if (keyword == "element") {
        element(words);
      } else if (keyword == "property") {
        property(words);
      } else if (keyword == "end_header") {
        ended = true;
      } else {
        error("unknown keyword '" + keyword + "'");
      }
    }
    if (!ended) fail(name_, "header has no end_header line (file truncated?)");
    if (!have_format) fail(name_, "header has no format line");
    header_.lines = line_number_;
    return std::move(header_);
  }

 private:
  bool next_line() {
    if (!std::getline(in_, line_)) return false;
    ++line_number_;
    if (!line_.empty() && line_.back() == '\r') line_.pop_back();
    return true;
  }
  [[noreturn]] void error(const std::string& what) {
    fail(name_, "header line " + std::to_string(line_number_) + ": " + what);
  }

  void format(std::istringstream& words) {
    std::string format, version;
    words >> format >> version;
    if (format == "ascii")
      header_.encoding = Encoding::kAscii;
    else if (format == "binary_little_endian")
      header_.encoding = Encoding::kLittle;
    else if (format == "binary_big_endian")
      header_.encoding = Encoding::kBig;
    else
      error("unknown format '" + format + "'");
    if (version != "1.0") error("unsupported PLY version '" + version + "'");
  }

  void element(std::istringstream& words) {
    Element element;
    long long count = -1;
    words >> element.name >> count;
    if (element.name.empty() || !words || count < 0) error("malformed element line");
    element.count = static_cast<std::size_t>(count);
    header_.elements.push_back(std::move(element));
  }

  void property(std::istringstream& words) {
    if (header_.elements.empty()) error("property before any element");
    Property property;
    std::string type;
    words >> type;
    if (type == "list") {
      std::string count_type, item_type;
      words >> count_type >> item_type >> property.name;
      property.is_list = true;
      if (!parse_type(count_type, &property.count_type) || is_float(property.count_type))
        error("bad list count type '" + count_type + "'");
      if (!parse_type(item_type, &property.type))
        error("unknown property type '" + item_type + "'");
    } else {
      words >> property.name;
      if (!parse_type(type, &property.type)) error("unknown property type '" + type + "'");
    }
    if (property.name.empty()) error("property without a name");
    header_.elements.back().properties.push_back(property);
  }

  std::istream& in_;
  const std::string& name_;
  std::string line_;
  std::size_t line_number_ = 0;
  PlyHeader header_;
};

// Reads and drops the `n` items of one list property.
void skip_items(Body& body, const Property& property, double n, const char* what, std::size_t i) {
  for (long long k = 0; k < static_cast<long long>(n); ++k) body.read(property.type, what, i);
}

// The vertex element: position, normal and colour when all three of each are there.
void read_vertices(Body& body, const Element& element, Mesh& mesh, const std::string& name) {
  const char* what = element.name.c_str();
  // Slot of each property: 0..2 position, 3..5 normal, 6..8 colour, -1 ignored.
  static const char* kNames[] = {"x", "y", "z", "nx", "ny", "nz", "red", "green", "blue"};
  std::vector<int> slot(element.properties.size(), -1);
  bool seen[9] = {};
  Type colour_type = Type::kUint8;
  for (std::size_t p = 0; p < element.properties.size(); ++p) {
    const Property& property = element.properties[p];
    for (int s = 0; s < 9; ++s)
      if (property.name == kNames[s] && !property.is_list) {
        slot[p] = s;
        seen[s] = true;
        if (s >= 6) colour_type = property.type;
      }
  }
  if (!seen[0] || !seen[1] || !seen[2])
    fail(name, "vertex element lacks one of the properties x, y, z");
  const bool normals = seen[3] && seen[4] && seen[5];
  const bool colours = seen[6] && seen[7] && seen[8];
  mesh.vertices.resize(element.count);
  if (normals) mesh.normals.resize(element.count);
  if (colours) mesh.colours.resize(element.count);
  for (std::size_t i = 0; i < element.count; ++i) {
    double values[9] = {};
    for (std::size_t p = 0; p < element.properties.size(); ++p) {
      const Property& property = element.properties[p];
      if (property.is_list) {
        const double n = body.read(property.count_type, what, i);
        if (n < 0) fail(name, "negative list length in vertex " + std::to_string(i));
        skip_items(body, property, n, what, i);
        continue;
      }
      const double value = body.read(property.type, what, i);
      if (slot[p] >= 0) values[slot[p]] = value;
    }
    mesh.vertices[i] = Eigen::Vector3d(values[0], values[1], values[2]).cast<float>();
    if (normals) mesh.normals[i] = Eigen::Vector3d(values[3], values[4], values[5]).cast<float>();
    if (colours)
      mesh.colours[i] = {to_colour(values[6], colour_type), to_colour(values[7], colour_type),
                         to_colour(values[8], colour_type)};
  }
}

// The face element: the vertex_indices list of each face, polygons fanned into triangles.
void read_faces(Body& body, const Element& element, bool have_vertices, Mesh& mesh,
                const std::string& name) {
  const char* what = element.name.c_str();
  int index_property = -1;
  for (std::size_t p = 0; p < element.properties.size(); ++p) {
    const Property& property = element.properties[p];
    if (property.is_list &&
        (property.name == "vertex_indices" || property.name == "vertex_index")) {
      if (is_float(property.type))
        fail(name, "face property '" + property.name + "' has a floating-point type");
      index_property = static_cast<int>(p);
    }
  }
  if (index_property < 0) fail(name, "face element lacks a vertex_indices list");
  mesh.triangles.reserve(element.count);
  std::vector<std::uint32_t> corners;
  for (std::size_t i = 0; i < element.count; ++i) {
    for (std::size_t p = 0; p < element.properties.size(); ++p) {
      const Property& property = element.properties[p];
      if (!property.is_list) {
        body.read(property.type, what, i);
        continue;
      }
      const double n = body.read(property.count_type, what, i);
      if (n < 0) fail(name, "negative list length in face " + std::to_string(i));
      if (static_cast<int>(p) != index_property) {
        skip_items(body, property, n, what, i);
        continue;
      }
      corners.clear();
      for (long long k = 0; k < static_cast<long long>(n); ++k) {
        const double index = body.read(property.type, what, i);
        if (index < 0 || index >= static_cast<double>(mesh.vertices.size()))
          fail(name, "face " + std::to_string(i) + " references vertex " +
                         std::to_string(static_cast<long long>(index)) + " but there are " +
                         std::to_string(mesh.vertices.size()) + " vertices" +
                         (have_vertices ? "" : " (faces before vertices)"));
        corners.push_back(static_cast<std::uint32_t>(index));
      }
      // Polygons become a fan of triangles; fewer than three corners carry no surface.
      for (std::size_t k = 2; k < corners.size(); ++k)
        mesh.triangles.push_back({corners[0], corners[k - 1], corners[k]});
    }
  }
}

// An unknown element (edge, material, ...): read and drop its items.
void skip_element(Body& body, const Element& element) {
  const char* what = element.name.c_str();
  for (std::size_t i = 0; i < element.count; ++i)
    for (const Property& property : element.properties) {
      if (property.is_list)
        skip_items(body, property, body.read(property.count_type, what, i), what, i);
      else
        body.read(property.type, what, i);
    }
}
}  // namespace

void write_ply(std::ostream& out, const Mesh& mesh, PlyFormat format, const std::string& name) {
  check_writable(mesh, name);
  write_ply_header(out, mesh, format);
  const bool normals = !mesh.normals.empty();
  const bool colours = !mesh.colours.empty();
  std::string buffer;
  constexpr std::size_t kChunk = 1 << 20;
  buffer.reserve(kChunk + 256);
  auto flush_if_full = [&] {
    if (buffer.size() >= kChunk) {
      out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      buffer.clear();
    }
  };
  if (format == PlyFormat::kBinaryLittleEndian) {
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      for (int k = 0; k < 3; ++k) put_le(buffer, mesh.vertices[i][k]);
      if (normals)
        for (int k = 0; k < 3; ++k) put_le(buffer, mesh.normals[i][k]);
      if (colours) buffer.append(reinterpret_cast<const char*>(mesh.colours[i].data()), 3);
      flush_if_full();
    }
    for (const auto& t : mesh.triangles) {
      buffer.push_back(3);
      for (int k = 0; k < 3; ++k) put_le(buffer, static_cast<std::int32_t>(t[k]));
      flush_if_full();
    }
  } else {
    char line[256];
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      const auto& v = mesh.vertices[i];
      int n = std::snprintf(line, sizeof line, "%.9g %.9g %.9g", v.x(), v.y(), v.z());
      buffer.append(line, static_cast<std::size_t>(n));
      if (normals) {
        const auto& m = mesh.normals[i];
        n = std::snprintf(line, sizeof line, " %.9g %.9g %.9g", m.x(), m.y(), m.z());
        buffer.append(line, static_cast<std::size_t>(n));
      }
      if (colours) {
        const auto& c = mesh.colours[i];
        n = std::snprintf(line, sizeof line, " %u %u %u", c[0], c[1], c[2]);
        buffer.append(line, static_cast<std::size_t>(n));
      }
      buffer.push_back('\n');
      flush_if_full();
    }
    for (const auto& t : mesh.triangles) {
      const int n = std::snprintf(line, sizeof line, "3 %u %u %u\n", t[0], t[1], t[2]);
      buffer.append(line, static_cast<std::size_t>(n));
      flush_if_full();
    }
  }
  out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  check_stream(out, name);
}

void write_obj(std::ostream& out, const Mesh& mesh, const std::string& name) {
  check_writable(mesh, name);
  const bool normals = !mesh.normals.empty();
  const bool colours = !mesh.colours.empty();
  std::string buffer;
  buffer.reserve(1 << 20);
  buffer += "# written by comap\n";
  char line[256];
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const auto& v = mesh.vertices[i];
    int n = std::snprintf(line, sizeof line, "v %.9g %.9g %.9g", v.x(), v.y(), v.z());
    buffer.append(line, static_cast<std::size_t>(n));
    if (colours) {
      const auto& c = mesh.colours[i];
      n = std::snprintf(line, sizeof line, " %.6g %.6g %.6g", c[0] / 255.0, c[1] / 255.0,
                        c[2] / 255.0);
      buffer.append(line, static_cast<std::size_t>(n));
    }
    buffer.push_back('\n');
  }
  if (normals)
    for (const auto& m : mesh.normals) {
      const int n = std::snprintf(line, sizeof line, "vn %.9g %.9g %.9g\n", m.x(), m.y(), m.z());
      buffer.append(line, static_cast<std::size_t>(n));
    }
  for (const auto& t : mesh.triangles) {
    const unsigned a = t[0] + 1, b = t[1] + 1, c = t[2] + 1;  // OBJ counts from 1
    const int n =
        normals ? std::snprintf(line, sizeof line, "f %u//%u %u//%u %u//%u\n", a, a, b, b, c, c)
                : std::snprintf(line, sizeof line, "f %u %u %u\n", a, b, c);
    buffer.append(line, static_cast<std::size_t>(n));
    if (buffer.size() > (1 << 20)) {
      out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      buffer.clear();
    }
  }
  out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  check_stream(out, name);
}

Mesh read_ply(std::istream& in, const std::string& name) {
  const PlyHeader header = HeaderReader(in, name).read();
  Body body(std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()),
            header.encoding, header.lines + 1, name);
  Mesh mesh;
  bool have_vertices = false;
  for (const Element& element : header.elements) {
    body.check_count(element);
    if (element.name == "vertex") {
      if (have_vertices) fail(name, "more than one vertex element");
      have_vertices = true;
      read_vertices(body, element, mesh, name);
    } else if (element.name == "face") {
      read_faces(body, element, have_vertices, mesh, name);
    } else {
      skip_element(body, element);
    }
  }
  if (!have_vertices) fail(name, "no vertex element");
  return mesh;
}

void write_ply_file(const std::string& path, const Mesh& mesh, PlyFormat format) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) fail(path, std::string("cannot open for writing: ") + std::strerror(errno));
  write_ply(out, mesh, format, path);
}

void write_obj_file(const std::string& path, const Mesh& mesh) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) fail(path, std::string("cannot open for writing: ") + std::strerror(errno));
  write_obj(out, mesh, path);
}

Mesh read_ply_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::string("cannot open for reading: ") + std::strerror(errno));
  return read_ply(in, path);
}

}  // namespace comap::mesh
