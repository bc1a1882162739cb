#include "core/geometry/vdb_mesh.h"

#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <filesystem>

#include "core/util/error.h"

namespace brt {
namespace {

std::string grid_list(openvdb::io::File& file) {
  std::string names;
  for (auto it = file.beginName(); it != file.endName(); ++it) names += (names.empty() ? "" : ", ") + it.gridName();
  return names.empty() ? "none" : names;
}

}  // namespace

TriangleMesh mesh_level_set(const std::string& path, const std::string& grid_name) {
  if (!std::filesystem::exists(path)) throw Error(path + ": no such file");
  openvdb::initialize();
  openvdb::FloatGrid::Ptr grid;
  try {
    openvdb::io::File file(path);
    file.open();
    if (grid_name.empty()) {
      for (auto it = file.beginName(); it != file.endName() && !grid; ++it)
        grid = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid(it.gridName()));
      if (!grid) throw Error(path + ": no float grid (grids: " + grid_list(file) + ")");
    } else {
      if (!file.hasGrid(grid_name))
        throw Error(path + ": no grid named '" + grid_name + "' (grids: " + grid_list(file) + ")");
      grid = openvdb::gridPtrCast<openvdb::FloatGrid>(file.readGrid(grid_name));
      if (!grid) throw Error(path + ": grid '" + grid_name + "' is not a float grid");
    }
    file.close();
  } catch (const openvdb::Exception& e) {
    throw Error(path + ": cannot read OpenVDB file: " + e.what());
  }
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(*grid, points, triangles, quads, 0.0, 0.0);
  TriangleMesh mesh;
  for (const openvdb::Vec3s& p : points) mesh.positions.insert(mesh.positions.end(), {p.x(), p.y(), p.z()});
  for (const openvdb::Vec3I& t : triangles) mesh.indices.insert(mesh.indices.end(), {t.x(), t.y(), t.z()});
  for (const openvdb::Vec4I& q : quads)
    mesh.indices.insert(mesh.indices.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
  if (mesh.indices.empty()) throw Error(path + ": level set has no zero crossing (empty surface)");
  compute_vertex_normals(mesh);
  return mesh;
}

}  // namespace brt
