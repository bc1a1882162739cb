#include "compressor/light/adaptive_samples.h"

#include <algorithm>
#include <cmath>
#include <queue>

#include "core/sphere/latlong.h"

namespace brt {
namespace {

constexpr int kRootSize = 32;

struct Node {
  int x0, y0, x1, y1;
  double merge_loss = 0;
  SphereSample sample;
  int first_child = -1;  // children are stored consecutively
  int child_count = 0;
};

Node make_node(const Image& map, const LatLongGrid& grid, int x0, int y0, int x1, int y1) {
  Node n{x0, y0, x1, y1, 0, {}, -1, 0};
  double area = 0;
  Vec3 centroid;
  Rgb sum;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const double omega = grid.solid_angle(y);
      area += omega;
      centroid = centroid + omega * grid.direction(x, y);
      sum += omega * map.at(x, y);
    }
  const Rgb mean = (1.0 / area) * sum;
  double energy = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      n.merge_loss += grid.solid_angle(y) * sum_of_squares(map.at(x, y) - mean);
      energy += grid.solid_angle(y) * sum_of_squares(map.at(x, y));
    }
  // What rounding leaves of the loss of a flat block is no detail to split for.
  if (n.merge_loss <= 1e-12 * energy) n.merge_loss = 0;
  n.sample = {normalized(centroid), area, mean, 0.5 * M_PI * std::max(x1 - x0, y1 - y0) / map.height};
  return n;
}

void split(const Image& map, const LatLongGrid& grid, std::vector<Node>& nodes, int index) {
  const Node parent = nodes[index];
  const int xm = (parent.x0 + parent.x1 + 1) / 2, ym = (parent.y0 + parent.y1 + 1) / 2;
  nodes[index].first_child = static_cast<int>(nodes.size());
  for (const auto& [ya, yb] : {std::pair{parent.y0, ym}, std::pair{ym, parent.y1}})
    for (const auto& [xa, xb] : {std::pair{parent.x0, xm}, std::pair{xm, parent.x1}}) {
      if (xa == xb || ya == yb) continue;
      nodes.push_back(make_node(map, grid, xa, ya, xb, yb));
      ++nodes[index].child_count;
    }
}

void collect_leaves(const std::vector<Node>& nodes, int index, std::vector<SphereSample>& out) {
  const Node& n = nodes[index];
  if (n.child_count == 0) {
    out.push_back(n.sample);
    return;
  }
  for (int c = 0; c < n.child_count; ++c) collect_leaves(nodes, n.first_child + c, out);
}

}  // namespace

std::vector<SphereSample> adaptive_samples(const Image& map, int budget) {
  const LatLongGrid grid{map.width, map.height};
  std::vector<Node> nodes;
  for (int y = 0; y < map.height; y += kRootSize)
    for (int x = 0; x < map.width; x += kRootSize)
      nodes.push_back(
          make_node(map, grid, x, y, std::min(x + kRootSize, map.width), std::min(y + kRootSize, map.height)));
  const int roots = static_cast<int>(nodes.size());
  // Largest loss first; among equal losses the earlier node, for determinism.
  auto lower_priority = [&](int a, int b) {
    return nodes[a].merge_loss != nodes[b].merge_loss ? nodes[a].merge_loss < nodes[b].merge_loss : a > b;
  };
  std::priority_queue<int, std::vector<int>, decltype(lower_priority)> queue(lower_priority);
  for (int i = 0; i < roots; ++i) queue.push(i);
  int leaves = roots;
  while (!queue.empty()) {
    const int index = queue.top();
    queue.pop();
    const Node& n = nodes[index];
    const int pixels = (n.x1 - n.x0) * (n.y1 - n.y0);
    const int children = std::min(2, n.x1 - n.x0) * std::min(2, n.y1 - n.y0);
    if (n.merge_loss <= 0 || pixels == 1 || leaves + children - 1 > budget) break;
    split(map, grid, nodes, index);
    leaves += children - 1;
    for (int c = 0; c < nodes[index].child_count; ++c) queue.push(nodes[index].first_child + c);
  }
  std::vector<SphereSample> samples;
  samples.reserve(leaves);
  for (int i = 0; i < roots; ++i) collect_leaves(nodes, i, samples);
  return samples;
}

}  // namespace brt
