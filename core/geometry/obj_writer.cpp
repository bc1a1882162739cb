#include "core/geometry/obj_writer.h"

#include <fmt/format.h>

#include "core/util/atomic_file.h"

namespace brt {

void write_obj(const TriangleMesh& mesh, const std::string& path, const std::vector<std::string>& comments) {
  std::string text;
  for (const std::string& c : comments) text += "# " + c + "\n";
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    text += fmt::format("v {:.9g} {:.9g} {:.9g}\n", mesh.positions[3 * v], mesh.positions[3 * v + 1],
                        mesh.positions[3 * v + 2]);
  for (std::size_t v = 0; v < mesh.uvs.size() / 2; ++v)
    text += fmt::format("vt {:.9g} {:.9g}\n", mesh.uvs[2 * v], mesh.uvs[2 * v + 1]);
  for (std::size_t v = 0; v < mesh.normals.size() / 3; ++v)
    text +=
        fmt::format("vn {:.9g} {:.9g} {:.9g}\n", mesh.normals[3 * v], mesh.normals[3 * v + 1], mesh.normals[3 * v + 2]);
  const bool uv = !mesh.uvs.empty(), n = !mesh.normals.empty();
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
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

}  // namespace brt
