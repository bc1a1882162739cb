#include "core/geometry/obj_writer.h"

#include <fmt/format.h>

#include "core/util/atomic_file.h"

namespace brt {

namespace {

std::string material_name(const std::string& name) { return name.empty() ? "default" : name; }

}  // namespace

void write_obj(const TriangleMesh& mesh, const std::string& path, const std::vector<std::string>& comments,
               const std::string& mtllib) {
  std::string text;
  for (const std::string& c : comments) text += "# " + c + "\n";
  const bool regions = !mtllib.empty() && !mesh.material_names.empty();
  if (regions) text += "mtllib " + mtllib + "\n";
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    text += fmt::format("v {:.9g} {:.9g} {:.9g}\n", mesh.positions[3 * v], mesh.positions[3 * v + 1],
                        mesh.positions[3 * v + 2]);
  for (std::size_t v = 0; v < mesh.uvs.size() / 2; ++v)
    text += fmt::format("vt {:.9g} {:.9g}\n", mesh.uvs[2 * v], mesh.uvs[2 * v + 1]);
  for (std::size_t v = 0; v < mesh.normals.size() / 3; ++v)
    text +=
        fmt::format("vn {:.9g} {:.9g} {:.9g}\n", mesh.normals[3 * v], mesh.normals[3 * v + 1], mesh.normals[3 * v + 2]);
  const bool uv = !mesh.uvs.empty(), n = !mesh.normals.empty();
  std::size_t current = mesh.material_names.size();  // no usemtl written yet
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const std::size_t m = mesh.triangle_materials.empty() ? 0 : mesh.triangle_materials[t];
    if (regions && m != current) text += "usemtl " + material_name(mesh.material_names[m]) + "\n", current = m;
    text += "f";
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t i = mesh.indices[3 * t + k] + 1;
      text += uv && n ? fmt::format(" {0}/{0}/{0}", i)
              : uv    ? fmt::format(" {0}/{0}", i)
              : n     ? fmt::format(" {0}//{0}", i)
                      : fmt::format(" {}", i);
    }
    text += "\n";
  }
  write_file_atomically(path, std::vector<std::uint8_t>(text.begin(), text.end()));
}

void write_mtl(const std::vector<MtlMaterial>& materials, const std::string& path) {
  std::string text;
  for (const MtlMaterial& m : materials)
    text += fmt::format("newmtl {}\nKd {:.9g} {:.9g} {:.9g}\nKe {:.9g} {:.9g} {:.9g}\n", material_name(m.name),
                        m.diffuse.r, m.diffuse.g, m.diffuse.b, m.emission.r, m.emission.g, m.emission.b);
  write_file_atomically(path, std::vector<std::uint8_t>(text.begin(), text.end()));
}

}  // namespace brt
