#include "core/sphere/icosphere.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

namespace brt {
namespace {

using Triangle = std::array<int, 3>;

void icosahedron(std::vector<Vec3>& vertices, std::vector<Triangle>& faces) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const double raw[12][3] = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                             {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  for (const auto& v : raw) vertices.push_back(normalized(Vec3{v[0], v[1], v[2]}));
  faces = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
           {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
           {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
}

// Splits every triangle into four; the new vertex of an edge is created once and shared.
void subdivide(std::vector<Vec3>& vertices, std::vector<Triangle>& faces) {
  std::map<std::pair<int, int>, int> midpoint_of_edge;
  auto midpoint = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    const auto found = midpoint_of_edge.find(key);
    if (found != midpoint_of_edge.end()) return found->second;
    vertices.push_back(normalized(vertices[a] + vertices[b]));
    const int index = static_cast<int>(vertices.size()) - 1;
    midpoint_of_edge.emplace(key, index);
    return index;
  };
  std::vector<Triangle> finer;
  finer.reserve(faces.size() * 4);
  for (const Triangle& f : faces) {
    const int ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
    finer.push_back({f[0], ab, ca});
    finer.push_back({f[1], bc, ab});
    finer.push_back({f[2], ca, bc});
    finer.push_back({ab, bc, ca});
  }
  faces = std::move(finer);
}

}  // namespace

int icosphere_size(int level) { return 10 * (1 << (2 * level)) + 2; }

int icosphere_level_for_size(int count) {
  for (int level = 0; level <= kMaxIcosphereLevel; ++level)
    if (icosphere_size(level) == count) return level;
  return -1;
}

std::vector<Vec3> icosphere_directions(int level) {
  std::vector<Vec3> vertices;
  std::vector<Triangle> faces;
  icosahedron(vertices, faces);
  for (int i = 0; i < level; ++i) subdivide(vertices, faces);
  return vertices;
}

double icosphere_spacing(int level) {
  // N points of a hexagonal lattice each own (sqrt(3) / 2) d^2 of the sphere's 4 pi.
  return std::sqrt(8.0 * M_PI / (std::sqrt(3.0) * icosphere_size(level)));
}

double icosphere_bandwidth(int level) {
  // exp(lambda (cos d - 1)) = overlap, with 1 - cos d written as 2 sin^2(d / 2).
  const double half_sin = std::sin(0.5 * icosphere_spacing(level));
  return -std::log(kNeighbourOverlap) / (2.0 * half_sin * half_sin);
}

}  // namespace brt
