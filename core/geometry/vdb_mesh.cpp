#include "core/geometry/vdb_mesh.h"

#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <cmath>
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

namespace {

TriangleMesh mesh_grid(const openvdb::FloatGrid& grid) {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
  std::vector<openvdb::Vec4I> quads;
  openvdb::tools::volumeToMesh(grid, points, triangles, quads, 0.0, 0.0);
  TriangleMesh mesh;
  for (const openvdb::Vec3s& p : points) mesh.positions.insert(mesh.positions.end(), {p.x(), p.y(), p.z()});
  for (const openvdb::Vec3I& t : triangles) mesh.indices.insert(mesh.indices.end(), {t.x(), t.y(), t.z()});
  for (const openvdb::Vec4I& q : quads) mesh.indices.insert(mesh.indices.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
  if (!mesh.indices.empty()) compute_vertex_normals(mesh);
  return mesh;
}

}  // namespace

TriangleMesh mesh_implicit(const std::function<double(Vec3)>& f, Vec3 lo, Vec3 hi, double voxel) {
  openvdb::initialize();
  const float band = static_cast<float>(3 * voxel);
  openvdb::FloatGrid::Ptr grid = openvdb::FloatGrid::create(band);
  grid->setTransform(openvdb::math::Transform::createLinearTransform(voxel));
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  auto accessor = grid->getAccessor();
  const openvdb::Coord a(static_cast<int>(std::floor(lo.x / voxel)), static_cast<int>(std::floor(lo.y / voxel)),
                         static_cast<int>(std::floor(lo.z / voxel)));
  const openvdb::Coord b(static_cast<int>(std::ceil(hi.x / voxel)), static_cast<int>(std::ceil(hi.y / voxel)),
                         static_cast<int>(std::ceil(hi.z / voxel)));
  for (int i = a.x(); i <= b.x(); ++i)
    for (int j = a.y(); j <= b.y(); ++j)
      for (int k = a.z(); k <= b.z(); ++k) {
        const double v = f({i * voxel, j * voxel, k * voxel});
        // Outside the band the grid keeps its background (+band: outside); inside, -band.
        if (std::fabs(v) < band)
          accessor.setValue({i, j, k}, static_cast<float>(v));
        else if (v < 0)
          accessor.setValue({i, j, k}, -band);
      }
  return mesh_grid(*grid);
}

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
  TriangleMesh mesh = mesh_grid(*grid);
  if (mesh.indices.empty()) throw Error(path + ": level set has no zero crossing (empty surface)");
  return mesh;
}

}  // namespace brt
