#pragma once
// Ray tracing in the infinite periodic repetition of a tile: the tile's geometry lives in
// one Embree scene and a ray is traced cell by cell, moved back into the tile whenever it
// crosses a cell boundary, until it hits something or leaves the shell (the slab between
// the lowest and the highest point of the tile) through its top or bottom.
#include "core/trace/embree_device.h"

namespace brt {

struct TileHit {
  Vec3 position;  // in the periodic plane (not wrapped)
  Vec3 normal;    // unit, shading normal when the mesh has normals
  Vec3 geometric_normal;
};

class PeriodicTracer {
 public:
  explicit PeriodicTracer(const TriangleMesh& tile);

  double top() const { return top_; }
  double bottom() const { return bottom_; }
  // First hit along the ray; false when it leaves the shell first.
  bool intersect(Vec3 origin, Vec3 direction, TileHit& hit) const;
  bool occluded(Vec3 origin, Vec3 direction) const;

 private:
  const TriangleMesh& mesh_;
  EmbreeDevice device_;
  EmbreeScene scene_;
  double bottom_ = 0, top_ = 0;
};

}  // namespace brt
