// PLY: header, then "vertex" (x y z, optional nx ny nz, u v / s t / texture_u texture_v)
// and "face" (a list of vertex indices) elements in ASCII or binary; other elements and
// properties are skipped.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/geometry/mesh_io.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace brt {
namespace {

struct Property {
  std::string name;
  std::string type;        // scalar type, or the item type of a list
  std::string count_type;  // non-empty for lists
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

int type_size(const std::string& type, const std::string& path) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" || type == "float32")
    return 4;
  if (type == "double" || type == "float64") return 8;
  throw Error(path + ": unknown PLY property type '" + type + "'");
}

class PlyReader {
 public:
  PlyReader(std::istream& in, std::string path, std::string format)
      : in_(in), path_(std::move(path)), ascii_(format == "ascii"), swap_(format == "binary_big_endian") {}

  double read(const std::string& type) {
    if (ascii_) {
      double v;
      if (!(in_ >> v)) fail();
      return v;
    }
    unsigned char bytes[8];
    const int n = type_size(type, path_);
    if (!in_.read(reinterpret_cast<char*>(bytes), n)) fail();
    if (swap_) std::reverse(bytes, bytes + n);
    return decode(type, bytes);
  }

 private:
  [[noreturn]] void fail() const { throw Error(path_ + ": PLY data is truncated or malformed"); }

  static double decode(const std::string& t, const unsigned char* b) {
    auto as = [b](auto v) {
      std::memcpy(&v, b, sizeof v);
      return static_cast<double>(v);
    };
    if (t == "char" || t == "int8") return as(std::int8_t{});
    if (t == "uchar" || t == "uint8") return as(std::uint8_t{});
    if (t == "short" || t == "int16") return as(std::int16_t{});
    if (t == "ushort" || t == "uint16") return as(std::uint16_t{});
    if (t == "int" || t == "int32") return as(std::int32_t{});
    if (t == "uint" || t == "uint32") return as(std::uint32_t{});
    if (t == "float" || t == "float32") return as(float{});
    return as(double{});
  }

  std::istream& in_;
  std::string path_;
  bool ascii_, swap_;
};

std::vector<Element> read_header(std::istream& in, const std::string& path, std::string& format) {
  std::string line;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0) throw Error(path + ": not a PLY file (no 'ply' signature)");
  std::vector<Element> elements;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "end_header") return elements;
    if (word == "format") {
      words >> format;
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
        throw Error(path + ": unknown PLY format '" + format + "'");
    } else if (word == "element") {
      Element e;
      if (!(words >> e.name >> e.count)) throw Error(path + ": malformed PLY line '" + line + "'");
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty()) throw Error(path + ": PLY property before any element");
      Property p;
      std::string type;
      words >> type;
      if (type == "list")
        words >> p.count_type >> p.type;
      else
        p.type = type;
      if (!(words >> p.name)) throw Error(path + ": malformed PLY line '" + line + "'");
      type_size(p.type, path);
      elements.back().properties.push_back(p);
    }
  }
  throw Error(path + ": PLY header has no end_header");
}

void read_vertices(PlyReader& reader, const Element& e, TriangleMesh& mesh, const std::string& path) {
  auto has = [&](const char* n) {
    return std::any_of(e.properties.begin(), e.properties.end(), [&](const Property& p) { return p.name == n; });
  };
  if (!has("x") || !has("y") || !has("z")) throw Error(path + ": PLY vertex element has no x, y, z");
  const bool normals = has("nx") && has("ny") && has("nz");
  const char* u_name = has("u") ? "u" : has("s") ? "s" : has("texture_u") ? "texture_u" : nullptr;
  const char* v_name = has("v") ? "v" : has("t") ? "t" : has("texture_v") ? "texture_v" : nullptr;
  const bool uvs = u_name && v_name;
  for (std::size_t i = 0; i < e.count; ++i) {
    double p[3] = {}, n[3] = {}, uv[2] = {};
    for (const Property& prop : e.properties) {
      if (!prop.count_type.empty()) {  // a list property on vertices: skip its items
        const auto count = static_cast<std::size_t>(reader.read(prop.count_type));
        for (std::size_t k = 0; k < count; ++k) reader.read(prop.type);
        continue;
      }
      const double value = reader.read(prop.type);
      const std::string& name = prop.name;
      if (name == "x")
        p[0] = value;
      else if (name == "y")
        p[1] = value;
      else if (name == "z")
        p[2] = value;
      else if (name == "nx")
        n[0] = value;
      else if (name == "ny")
        n[1] = value;
      else if (name == "nz")
        n[2] = value;
      else if (u_name && name == u_name)
        uv[0] = value;
      else if (v_name && name == v_name)
        uv[1] = value;
    }
    for (double c : p) mesh.positions.push_back(static_cast<float>(c));
    if (normals)
      for (double c : n) mesh.normals.push_back(static_cast<float>(c));
    if (uvs)
      for (double c : uv) mesh.uvs.push_back(static_cast<float>(c));
  }
}

void read_faces(PlyReader& reader, const Element& e, TriangleMesh& mesh, const std::string& path) {
  for (std::size_t i = 0; i < e.count; ++i) {
    for (const Property& prop : e.properties) {
      if (prop.count_type.empty()) {
        reader.read(prop.type);
        continue;
      }
      const double count = reader.read(prop.count_type);
      if (count < 0 || count > 1e6) throw Error(path + ": PLY face " + std::to_string(i) + " has a bad vertex count");
      std::vector<std::uint32_t> polygon;
      for (int k = 0; k < static_cast<int>(count); ++k) {
        const double index = reader.read(prop.type);
        // Converting 1e30 or NaN to an index is undefined behaviour (it came out as 0).
        if (!(index >= 0 && index < 4294967295.0 && index == std::floor(index)))
          throw Error(path + ": PLY face " + std::to_string(i) + " has index " + std::to_string(index) +
                      ", expected a whole number in 0..4294967294");
        polygon.push_back(static_cast<std::uint32_t>(index));
      }
      if (prop.name != "vertex_indices" && prop.name != "vertex_index") continue;
      for (std::size_t k = 2; k < polygon.size(); ++k)  // fan triangulation
        mesh.indices.insert(mesh.indices.end(), {polygon[0], polygon[k - 1], polygon[k]});
    }
  }
}

}  // namespace

TriangleMesh load_ply(const std::string& path) {
  check_input_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open");
  std::string format;
  const std::vector<Element> elements = read_header(in, path, format);
  if (format.empty()) throw Error(path + ": PLY header has no format line");
  PlyReader reader(in, path, format);
  TriangleMesh mesh;
  for (const Element& e : elements) {
    if (e.name == "vertex")
      read_vertices(reader, e, mesh, path);
    else if (e.name == "face")
      read_faces(reader, e, mesh, path);
    else
      for (std::size_t i = 0; i < e.count; ++i)
        for (const Property& p : e.properties) {
          const std::size_t n = p.count_type.empty() ? 1 : static_cast<std::size_t>(reader.read(p.count_type));
          for (std::size_t k = 0; k < n; ++k) reader.read(p.type);
        }
  }
  check_mesh(mesh, path);
  return mesh;
}

}  // namespace brt
