#include "compressor/transfer/transfer_stages.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "core/util/progress.h"

namespace brt {
namespace {

using Index = Eigen::Index;

// Record layouts, one record per vertex:
//   direct:  rays (u64), |f|^2 and |f - fit|^2 (f64), rows x lobes floats (column-major);
//   reduced: energy outside W_o (f64), rows x rank floats;
//   bounceN: rays (u64), per channel rows x rank floats.
constexpr std::size_t kDirectHeader = 24, kReducedHeader = 8, kBounceHeader = 8;

std::size_t vertex_count(const StageContext& c, std::size_t o) {
  return c.scene.objects()[o].object->mesh.vertex_count();
}
std::size_t rows_of(const StageContext& c, std::size_t o) { return c.scene.objects()[o].light_basis_size(); }
std::size_t direct_bytes(const StageContext& c, std::size_t o) {
  return kDirectHeader + rows_of(c, o) * c.projector.lobe_count() * sizeof(float);
}
std::size_t reduced_bytes(const StageContext& c, std::size_t o, std::size_t rank) {
  return kReducedHeader + rows_of(c, o) * rank * sizeof(float);
}
std::size_t bounce_bytes(const StageContext& c, std::size_t o, std::size_t rank) {
  return kBounceHeader + 3 * rows_of(c, o) * rank * sizeof(float);
}
std::string bounce_stage(int bounce) { return fmt::format("bounce{}", bounce); }

template <typename T>
T read_value(const char* at) {
  T value;
  std::memcpy(&value, at, sizeof value);
  return value;
}

Eigen::Map<const Eigen::MatrixXf> matrix_at(const char* at, std::size_t rows, std::size_t cols) {
  return {reinterpret_cast<const float*>(at), static_cast<Index>(rows), static_cast<Index>(cols)};
}

// Computes the records of the vertices the checkpoint lacks, a chunk at a time (vertices
// in parallel within it), appending each chunk as it completes. prepare(begin, count) runs
// before each chunk's vertices (e.g. reads what they need).
template <typename Compute, typename Prepare>
void run_chunks(const StageContext& c, const std::string& stage, std::size_t o, std::size_t record_bytes,
                const std::string& label, Compute compute, Prepare prepare) {
  const std::size_t n = vertex_count(c, o), first = c.checkpoint.done(stage, o);
  if (first >= n) return;
  Progress progress(first > 0 ? fmt::format("{} (resumed at vertex {})", label, first) : label, n - first);
  std::vector<char> records;
  for (std::size_t begin = first; begin < n; begin += c.chunk) {
    const std::size_t count = std::min(c.chunk, n - begin);
    records.assign(count * record_bytes, 0);
    prepare(begin, count);
#pragma omp parallel for schedule(dynamic, 8)
    for (std::size_t i = 0; i < count; ++i) {
      compute(begin + i, records.data() + i * record_bytes);
      progress.advance();
    }
    c.checkpoint.append(stage, o, records, count);
  }
  progress.finish();
}

// Reads a stage's records a chunk at a time: visit(first vertex, count, records).
template <typename Compute>
void run_chunks(const StageContext& c, const std::string& stage, std::size_t o, std::size_t record_bytes,
                const std::string& label, Compute compute) {
  run_chunks(c, stage, o, record_bytes, label, compute, [](std::size_t, std::size_t) {});
}

template <typename Visit>
void for_each_chunk(const StageContext& c, const std::string& stage, std::size_t o, std::size_t record_bytes,
                    Visit visit) {
  const std::size_t n = vertex_count(c, o);
  for (std::size_t begin = 0; begin < n; begin += c.chunk) {
    const std::size_t count = std::min(c.chunk, n - begin);
    const std::vector<char> records = c.checkpoint.read(stage, o, begin, count, record_bytes);
    visit(begin, count, records.data());
  }
}

// The leading `rank` eigenvectors of sum_v D_v^T D_v over one object's direct records, the
// sum over every step-th vertex (about 8192 of them: the basis is an estimate, the energy
// it leaves out is measured exactly by the reduction); partial sums per fixed group of
// vertices, added in order (the same at any thread count).
Eigen::MatrixXf object_lobe_basis(const StageContext& c, std::size_t o, std::size_t rank, double& norm2,
                                  double& residual2, std::uint64_t& rays) {
  const Index lobes = static_cast<Index>(c.projector.lobe_count());
  const std::size_t rows = rows_of(c, o), bytes = direct_bytes(c, o);
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(lobes, lobes);
  const std::size_t step = std::max<std::size_t>(1, vertex_count(c, o) / 8192);
  for_each_chunk(c, "direct", o, bytes, [&](std::size_t begin, std::size_t count, const char* records) {
    constexpr std::size_t kGroup = 64;
    const std::size_t groups = (count + kGroup - 1) / kGroup;
    std::vector<Eigen::MatrixXf> partial(groups);
#pragma omp parallel for schedule(dynamic)
    for (std::size_t g = 0; g < groups; ++g) {
      std::vector<std::size_t> used;
      for (std::size_t v = g * kGroup; v < std::min(count, (g + 1) * kGroup); ++v)
        if ((begin + v) % step == 0) used.push_back(v);
      Eigen::MatrixXf stacked(lobes, static_cast<Index>(used.size() * rows));  // D_v^T side by side
      for (std::size_t i = 0; i < used.size(); ++i)
        stacked.middleCols(static_cast<Index>(i * rows), static_cast<Index>(rows)) =
            matrix_at(records + used[i] * bytes + kDirectHeader, rows, static_cast<std::size_t>(lobes)).transpose();
      partial[g].noalias() = stacked * stacked.transpose();
    }
    for (const Eigen::MatrixXf& p : partial) gram += p.cast<double>();
    for (std::size_t v = 0; v < count; ++v) {
      rays += read_value<std::uint64_t>(records + v * bytes);
      norm2 += read_value<double>(records + v * bytes + 8);
      residual2 += read_value<double>(records + v * bytes + 16);
    }
  });
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(gram);
  const Index r = std::min<Index>(static_cast<Index>(rank), lobes);
  Eigen::MatrixXf basis(lobes, r);
  for (Index k = 0; k < r; ++k) {  // decreasing eigenvalues, largest-magnitude entry positive
    Eigen::VectorXd v = solver.eigenvectors().col(lobes - 1 - k);
    Index largest = 0;
    v.cwiseAbs().maxCoeff(&largest);
    basis.col(k) = (v[largest] < 0 ? Eigen::VectorXd(-v) : v).cast<float>();
  }
  return basis;
}

}  // namespace

void run_direct_stage(const StageContext& c) {
  for (std::size_t o = 0; o < c.scene.objects().size(); ++o)
    run_chunks(c, "direct", o, direct_bytes(c, o), "direct transfer of '" + c.scene.objects()[o].object->name + "'",
               [&](std::size_t v, char* record) {
                 const DirectVertex d = direct_vertex(c.scene, o, v, c.projector);
                 std::memcpy(record, &d.rays, 8);
                 std::memcpy(record + 8, &d.norm2, 8);
                 std::memcpy(record + 16, &d.residual2, 8);
                 std::memcpy(record + kDirectHeader, d.transfer.data(), d.transfer.size() * sizeof(float));
               });
}

std::vector<Eigen::MatrixXf> lobe_bases(const StageContext& c, std::size_t rank, DirectSummary& summary) {
  std::vector<Eigen::MatrixXf> bases;
  double norm2 = 0, residual2 = 0;
  Progress progress("lobe bases", c.scene.objects().size());
  for (std::size_t o = 0; o < c.scene.objects().size(); ++o) {
    bases.push_back(object_lobe_basis(c, o, rank, norm2, residual2, summary.rays));
    progress.advance();
  }
  progress.finish();
  summary.projection_error = norm2 > 0 ? std::sqrt(residual2 / norm2) : 0;
  return bases;
}

void run_reduce_stage(const StageContext& c, const std::vector<Eigen::MatrixXf>& bases) {
  for (std::size_t o = 0; o < c.scene.objects().size(); ++o) {
    const std::size_t rows = rows_of(c, o), lobes = c.projector.lobe_count(), rank = std::size_t(bases[o].cols()),
                      in_bytes = direct_bytes(c, o);
    std::vector<char> direct;  // the chunk's raw records
    std::size_t first = 0;
    run_chunks(
        c, "reduced", o, reduced_bytes(c, o, rank), "reduce '" + c.scene.objects()[o].object->name + "'",
        [&](std::size_t v, char* record) {
          const auto d = matrix_at(direct.data() + (v - first) * in_bytes + kDirectHeader, rows, lobes);
          const Eigen::MatrixXf reduced = d * bases[o];
          const double outside = std::max(0.0, d.cast<double>().squaredNorm() - reduced.cast<double>().squaredNorm());
          std::memcpy(record, &outside, 8);
          std::memcpy(record + kReducedHeader, reduced.data(), reduced.size() * sizeof(float));
        },
        [&](std::size_t begin, std::size_t count) {
          direct = c.checkpoint.read("direct", o, begin, count, in_bytes);
          first = begin;
        });
  }
}

TransferOrder load_order(const StageContext& c, const std::vector<Eigen::MatrixXf>& bases, int bounce) {
  TransferOrder order;
  order.grey = bounce == 0;
  order.change.resize(bases.size());
  for (std::size_t q = 0; q < bases.size(); ++q)
    for (std::size_t p = 0; p < bases.size(); ++p) order.change[q].push_back(bases[q].transpose() * bases[p]);
  for (std::size_t o = 0; o < c.scene.objects().size(); ++o) {
    const std::size_t rows = rows_of(c, o), rank = static_cast<std::size_t>(bases[o].cols());
    std::vector<RgbTransfer> vertices(vertex_count(c, o));
    const std::size_t bytes = bounce == 0 ? reduced_bytes(c, o, rank) : bounce_bytes(c, o, rank);
    for_each_chunk(c, bounce == 0 ? "reduced" : bounce_stage(bounce), o, bytes,
                   [&](std::size_t begin, std::size_t count, const char* records) {
                     for (std::size_t i = 0; i < count; ++i)
                       for (int ch = 0; ch < (bounce == 0 ? 1 : 3); ++ch)
                         vertices[begin + i][ch] =
                             matrix_at(records + i * bytes + 8 + ch * rows * rank * sizeof(float), rows, rank);
                   });
    order.objects.push_back(std::move(vertices));
  }
  return order;
}

void run_bounce_stage(const StageContext& c, const TransferOrder& previous, int bounce, int directions) {
  const std::vector<Vec3> dirs = fibonacci_sphere(directions);
  for (std::size_t o = 0; o < c.scene.objects().size(); ++o) {
    const std::size_t rank = static_cast<std::size_t>(previous.objects[o].front()[0].cols()),
                      per_channel = rows_of(c, o) * rank * sizeof(float);
    run_chunks(c, bounce_stage(bounce), o, bounce_bytes(c, o, rank),
               fmt::format("bounce {} of '{}'", bounce, c.scene.objects()[o].object->name),
               [&](std::size_t v, char* record) {
                 std::uint64_t rays = 0;
                 const RgbTransfer t = bounce_vertex(c.scene, previous, o, v, dirs, rays);
                 std::memcpy(record, &rays, 8);
                 for (int ch = 0; ch < 3; ++ch)
                   std::memcpy(record + kBounceHeader + ch * per_channel, t[ch].data(), per_channel);
               });
  }
}

ObjectFeatures object_features(const StageContext& c, std::size_t o, std::size_t rank, int bounces) {
  const std::size_t rows = rows_of(c, o), n = vertex_count(c, o), per_channel = rows * rank;
  ObjectFeatures out;
  out.features = FeatureMatrix::Zero(static_cast<Index>(n), static_cast<Index>(3 * per_channel));
  // Feature (ch, r, k) sits at (ch * rows + r) * rank + k; a record's matrix is rows x rank
  // column-major, element (r, k) at k * rows + r.
  auto add = [&](std::size_t v, int ch, const char* values) {
    const auto m = matrix_at(values, rows, rank);
    for (std::size_t r = 0; r < rows; ++r)
      for (std::size_t k = 0; k < rank; ++k)
        out.features(static_cast<Index>(v), static_cast<Index>((ch * rows + r) * rank + k)) +=
            m(static_cast<Index>(r), static_cast<Index>(k));
  };
  const std::size_t reduced = reduced_bytes(c, o, rank);
  for_each_chunk(c, "reduced", o, reduced, [&](std::size_t begin, std::size_t count, const char* records) {
    for (std::size_t i = 0; i < count; ++i) {
      out.outside_basis += read_value<double>(records + i * reduced);
      for (int ch = 0; ch < 3; ++ch) add(begin + i, ch, records + i * reduced + kReducedHeader);
    }
  });
  const std::size_t bytes = bounce_bytes(c, o, rank);
  for (int b = 1; b <= bounces; ++b)
    for_each_chunk(c, bounce_stage(b), o, bytes, [&](std::size_t begin, std::size_t count, const char* records) {
      for (std::size_t i = 0; i < count; ++i) {
        out.bounce_rays += read_value<std::uint64_t>(records + i * bytes);
        for (int ch = 0; ch < 3; ++ch)
          add(begin + i, ch, records + i * bytes + kBounceHeader + ch * per_channel * sizeof(float));
      }
    });
  return out;
}

}  // namespace brt
