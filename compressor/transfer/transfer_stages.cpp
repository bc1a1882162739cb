#include "compressor/transfer/transfer_stages.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <future>
#include <limits>

#include <fmt/format.h>

#include "core/math/eigen_pairs.h"
#include "core/sphere/fibonacci.h"
#include "core/util/large_buffer.h"
#include "core/util/parallel.h"
#include "core/util/progress.h"

namespace brt {
namespace {

using Index = Eigen::Index;

// Record layouts, one record per vertex (sample: per sampled vertex):
//   sample:  rays (u64), |f|^2 and |f - fit|^2 (f64), rows x lobes integrals (column-major);
//   direct:  the same header, rows x rank floats;
//   bounceN: rays (u64), per channel rows x rank floats.
constexpr std::size_t kReducedHeader = 24, kBounceHeader = 8;

std::size_t vertex_count(const StageContext& c, std::size_t o) {
  return c.scene.objects()[o].object->mesh.vertex_count();
}
std::size_t rows_of(const StageContext& c, std::size_t o) { return c.scene.objects()[o].light_basis_size(); }
// Every step-th vertex of object o is in its lobe sample: about 2048 of them.
std::size_t sample_step(const StageContext& c, std::size_t o) {
  return std::max<std::size_t>(1, vertex_count(c, o) / 2048);
}
std::size_t sample_size(const StageContext& c, std::size_t o) {
  return (vertex_count(c, o) + sample_step(c, o) - 1) / sample_step(c, o);
}
RecordLayout sample_layout(const StageContext& c, std::size_t o) {
  return {kReducedHeader + rows_of(c, o) * c.projector.lobe_count() * sizeof(float), 1, 2, sample_size(c, o)};
}
RecordLayout reduced_layout(const StageContext& c, std::size_t o, std::size_t rank) {
  return {kReducedHeader + rows_of(c, o) * rank * sizeof(float), 1, 2, vertex_count(c, o)};
}
RecordLayout bounce_layout(const StageContext& c, std::size_t o, std::size_t rank) {
  return {kBounceHeader + 3 * rows_of(c, o) * rank * sizeof(float), 1, 0, vertex_count(c, o)};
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

// Computes the records the checkpoint lacks (vertices, or the lobe sample's vertices), a
// chunk at a time (in parallel within it), appending each chunk as it completes: in rounds
// of one chunk per process, process p's the p-th, gathered to process 0 and appended there
// in order. compute(item, record) writes every byte of the record; prepare(begin, count)
// runs before each chunk.
// Tests fail a process other than 0 in the middle of a stage, as a lost node would:
// BRT_TEST_KILL_PROCESS=K:N kills process K (SIGKILL: no message, no clean-up) once it has
// computed its N-th chunk of the run.
void kill_for_test(const ProcessGroup& group) {
  static const char* setting = std::getenv("BRT_TEST_KILL_PROCESS");
  static int computed = 0;
  int process = -1, after = 0;
  if (setting && std::sscanf(setting, "%d:%d", &process, &after) == 2 && process == group.index() &&
      ++computed == after)
    std::raise(SIGKILL);
}

template <typename Compute, typename Prepare>
void run_chunks(const StageContext& c, const std::string& stage, std::size_t o, const RecordLayout& layout,
                const std::string& label, Compute compute, Prepare prepare) {
  ProcessGroup& group = c.processes;
  const std::size_t items = layout.records, bytes = layout.record_bytes,
                    first = group.broadcast_size(c.checkpoint ? c.checkpoint->done(stage, o, layout) : 0);
  if (first >= items) return;
  Progress progress(first > 0 ? fmt::format("{} (resumed at {})", label, first) : label, items - first);
  const std::size_t processes = std::size_t(group.count()), round = c.chunk * processes;
  std::vector<char> records;
  // Each round's chunks are appended to the checkpoint on a thread of their own while the
  // next round computes (the level-2 bunny's first bounce writes 3.2 GB: appending had been
  // 17.7 s of its 37.8 with the cores idle). It hands its own chunk's buffer back for the
  // round after (a fresh one would be page-faulted in again).
  std::future<std::vector<char>> appending;
  for (std::size_t start = first; start < items; start += round) {
    const std::size_t begin = std::min(items, start + std::size_t(group.index()) * c.chunk),
                      count = std::min(c.chunk, items - begin);
    if (records.capacity() < count * bytes)
      records = large_buffer(count * bytes);
    else
      records.resize(count * bytes);
    if (count > 0) prepare(begin, count);
    WorkerErrors errors;
#pragma omp parallel for schedule(dynamic, 8)
    for (std::size_t i = 0; i < count; ++i)
      errors.run(i, [&] {
        compute(begin + i, records.data() + i * bytes);
        progress.advance();
      });
    errors.rethrow();
    if (count > 0) kill_for_test(group);
    std::vector<std::vector<char>> chunks = group.gather(std::move(records));
    records = appending.valid() ? appending.get() : std::vector<char>{};  // rethrows the append's error
    appending = std::async(std::launch::async, [&, chunks = std::move(chunks)]() mutable {
      for (std::size_t p = 0; p < chunks.size(); ++p)
        if (!chunks[p].empty()) {
          c.checkpoint->append(stage, o, layout, chunks[p], chunks[p].size() / bytes);
          if (p > 0) progress.advance(chunks[p].size() / bytes);
        }
      std::vector<char> mine = chunks.empty() ? std::vector<char>{} : std::move(chunks[0]);
      mine.clear();
      return mine;
    });
  }
  if (appending.valid()) appending.get();
  progress.finish();
}

template <typename Compute>
void run_chunks(const StageContext& c, const std::string& stage, std::size_t o, const RecordLayout& layout,
                const std::string& label, Compute compute) {
  run_chunks(c, stage, o, layout, label, compute, [](std::size_t, std::size_t) {});
}

// Every chunk of a stage's records in order, read from process 0's checkpoint; `shared`:
// on every process (broadcast), else on process 0 only.
template <typename Visit>
void for_each_chunk(const StageContext& c, const std::string& stage, std::size_t o, const RecordLayout& layout,
                    Visit visit, bool shared = false) {
  const std::size_t n = layout.records;
  for (std::size_t begin = 0; begin < n; begin += c.chunk) {
    const std::size_t count = std::min(c.chunk, n - begin);
    std::vector<char> records = c.checkpoint ? c.checkpoint->read(stage, o, layout, begin, count) : std::vector<char>{};
    if (shared) c.processes.broadcast(records);
    visit(begin, count, records.data());
  }
}

// sum_v I_v^T I_v over the object's lobe sample (I_v: its integrals, rows x lobes): partial
// sums per fixed group of vertices, added in order (the same at any thread count).
Eigen::MatrixXd sample_scatter(const StageContext& c, std::size_t o) {
  const Index lobes = static_cast<Index>(c.projector.lobe_count());
  const RecordLayout layout = sample_layout(c, o);
  const std::size_t rows = rows_of(c, o), bytes = layout.record_bytes, sampled = layout.records;
  constexpr std::size_t kGroup = 32;
  const std::size_t groups = (sampled + kGroup - 1) / kGroup;
  std::vector<Eigen::MatrixXf> partial(groups);
  WorkerErrors errors;
#pragma omp parallel for schedule(dynamic)
  for (std::size_t g = 0; g < groups; ++g)
    errors.run(g, [&] {
      const std::size_t first = g * kGroup, count = std::min(sampled, first + kGroup) - first;
      const std::vector<char> records = c.checkpoint->read("sample", o, layout, first, count);
      Eigen::MatrixXf stacked(static_cast<Index>(count * rows), lobes);
      for (std::size_t i = 0; i < count; ++i)
        stacked.middleRows(static_cast<Index>(i * rows), static_cast<Index>(rows)) =
            matrix_at(records.data() + i * bytes + kReducedHeader, rows, static_cast<std::size_t>(lobes));
      // The lower triangle only: half the multiply-adds of the full product.
      partial[g] = Eigen::MatrixXf::Zero(lobes, lobes);
      partial[g].selfadjointView<Eigen::Lower>().rankUpdate(stacked.transpose());
      c.work.bases.multiply_adds += std::uint64_t(stacked.rows()) * std::uint64_t(lobes * (lobes + 1) / 2);
    });
  errors.rethrow();
  Eigen::MatrixXd scatter = Eigen::MatrixXd::Zero(lobes, lobes);
  for (const Eigen::MatrixXf& p : partial) scatter += p.cast<double>();
  return scatter.selfadjointView<Eigen::Lower>();
}

// A Gram-orthonormal basis of the subspace keeping most of the L2 energy over the sphere
// of the object's lobe sample (the basis is an estimate).
// `integrals`: the object's sample_scatter.
ObjectLobeBasis object_lobe_basis(const StageContext& c, std::size_t o, const Eigen::MatrixXd& integrals,
                                  std::size_t rank, double relative_error) {
  const Index lobes = static_cast<Index>(c.projector.lobe_count());
  const std::size_t n = vertex_count(c, o), sampled = sample_layout(c, o).records;
  // The subspace that keeps most of the sampled functions' L2 energy over the sphere
  // (c^T Gram c for coefficients c = I_v Gram^-1), not of their coefficients: the SRBFs overlap, so smooth
  // functions (the transfer's bulk) have small coefficients along the Gram's large
  // eigenvectors, and a coefficient-space PCA drops them (measured: BRT 23 % dark on the
  // bonn81 sponge at lobe rank 128). Eigenvectors V of L^T S L (Gram = L L^T, Cholesky),
  // mapped back: W = L^-T V, so W^T Gram W = I and a function's coordinates y = c Gram W have its
  // L2 norm as their length: the stages project in the Gram metric, and the compression's
  // least squares on y are least squares over the sphere (with W W^T instead, the
  // projection of the sample gained 3x energy on a ball and the vertex compression fitted
  // coefficients, not functions). With S = sum_v D_v^T D_v, D_v = I_v Gram^-1:
  // L^T S L = L^-1 (sum_v I_v^T I_v) L^-T, so the sample's integrals are used as they are,
  // not solved vertex by vertex. (The symmetric root Gram^1/2 in place of L gives the same W:
  // the two matrices are similar through an orthogonal one. The Cholesky factor is the
  // projector's own, where the root would cost an eigen-decomposition: 30 s at 2562 lobes.)
  Index r = std::min<Index>(static_cast<Index>(rank), lobes);
  ObjectLobeBasis out;
  // Decreasing energy (a lower rank is a prefix), each direction signed by its largest entry.
  const auto factor = c.projector.gram_factor().triangularView<Eigen::Lower>();
  const Eigen::MatrixXd half = factor.solve(integrals);                    // L^-1 sum_v I_v^T I_v
  const Eigen::MatrixXd metric = factor.solve(half.transpose());           // ... L^-T (the sum is symmetric)
  c.work.bases.multiply_adds += std::uint64_t(lobes) * std::uint64_t(lobes) * std::uint64_t(lobes);
  const EigenPairs pairs = leading_eigenpairs(metric, r);
  // The sample's energy over the sphere is trace(Gram S) = trace(L^-1 (sum_v I_v^T I_v) L^-T);
  // the projection onto W in the Gram metric keeps the leading eigenvalues of it.
  const double total = metric.trace();
  if (relative_error > 0) {  // the fewest directions whose left-out energy is within the error
    double kept = 0;
    Index enough = r;
    for (Index k = 0; k < r; ++k) {
      if (total - kept <= relative_error * relative_error * total) {
        enough = k;
        break;
      }
      kept += pairs.values(k);
    }
    r = std::max<Index>(1, enough);
  }
  Eigen::MatrixXd directions = factor.transpose().solve(pairs.vectors.leftCols(r));
  sign_by_largest_entry(directions);
  out.basis = directions.cast<float>();
  const double kept = pairs.values.head(r).sum();
  const double scale = double(n) / double(sampled);
  out.outside = std::max(0.0, total - kept) * scale;
  out.total = total * scale;
  return out;
}

void write_header(const DirectVertex& d, char* record) {
  std::memcpy(record, &d.rays, 8);
  std::memcpy(record + 8, &d.norm2, 8);
  std::memcpy(record + 16, &d.residual2, 8);
}

void count(StageWork& work, const DirectVertex& d) {
  work.rays += d.rays;
  work.multiply_adds += d.multiply_adds;
}

// The sample stage's record of object o's vertex v (a multiple of its sample step).
void sample_record(const StageContext& c, StageWork& work, std::size_t o, std::size_t v, char* record) {
  const DirectVertex d = direct_vertex(c.scene, o, v, c.projector);
  count(work, d);
  write_header(d, record);
  std::memcpy(record + kReducedHeader, d.inner.data(), d.inner.size() * sizeof(float));
}

// Process 0's lobe bases on every process.
void share_bases(ProcessGroup& group, std::vector<ObjectLobeBasis>& bases) {
  if (group.count() == 1) return;
  for (ObjectLobeBasis& b : bases) {
    ByteWriter w;
    w.put(b.outside);
    w.put(b.total);
    w.put_matrix(b.basis);
    group.broadcast(w.bytes);
    ByteReader r{w.bytes};
    b.outside = r.get<double>();
    b.total = r.get<double>();
    b.basis = r.get_matrix<Eigen::MatrixXf>();
  }
}

}  // namespace

void run_sample_stage(const StageContext& c) {
  for (std::size_t o = 0; o < c.scene.objects().size(); ++o)
    run_chunks(c, "sample", o, sample_layout(c, o), "lobe sample of '" + c.scene.objects()[o].object->name + "'",
               [&](std::size_t i, char* record) { sample_record(c, c.work.sample, o, i * sample_step(c, o), record); });
}

std::vector<ObjectLobeBasis> lobe_bases(const StageContext& c, std::size_t rank,
                                        const std::vector<double>& relative_errors,
                                        const std::vector<std::size_t>& ranks) {
  const std::size_t objects = c.scene.objects().size();
  std::vector<ObjectLobeBasis> bases(objects);
  if (c.checkpoint) {
    Progress progress("lobe bases", objects);
    std::vector<Eigen::MatrixXd> integrals;  // each a GEMM that uses every thread
    for (std::size_t o = 0; o < objects; ++o) integrals.push_back(sample_scatter(c, o));
    // An object's eigen-decomposition runs on one thread: the objects' run side by side.
    WorkerErrors errors;
#pragma omp parallel for schedule(dynamic, 1)
    for (std::size_t o = 0; o < objects; ++o)
      errors.run(o, [&] {
        bases[o] = object_lobe_basis(c, o, integrals[o], ranks.empty() ? rank : ranks[o], relative_errors.at(o));
        progress.advance();
      });
    errors.rethrow();
    progress.finish();
  }
  share_bases(c.processes, bases);
  return bases;
}

void run_direct_stage(const StageContext& c, const std::vector<ObjectLobeBasis>& bases) {
  for (std::size_t o = 0; o < c.scene.objects().size(); ++o) {
    const RecordLayout in_layout = sample_layout(c, o);
    const std::size_t rows = rows_of(c, o), lobes = c.projector.lobe_count(), step = sample_step(c, o),
                      in_bytes = in_layout.record_bytes;
    const Index rank = bases[o].basis.cols();
    const FoldedBasis folded(c.projector, bases[o].basis);
    std::vector<char> sampled;  // the sample records of the chunk's vertices
    std::size_t first = 0;      // the first of them
    run_chunks(
        c, "direct", o, reduced_layout(c, o, std::size_t(rank)),
        "direct transfer of '" + c.scene.objects()[o].object->name + "'",
        [&](std::size_t v, char* record) {
          auto reduced =
              Eigen::Map<Eigen::MatrixXf>(reinterpret_cast<float*>(record + kReducedHeader), Index(rows), rank);
          if (v % step == 0) {  // in the sample: computed already (on process 0: read back)
            std::vector<char> again;
            if (!c.checkpoint) {
              again.resize(in_bytes);
              sample_record(c, c.work.direct, o, v, again.data());
            }
            const char* in = c.checkpoint ? sampled.data() + (v / step - first) * in_bytes : again.data();
            std::memcpy(record, in, kReducedHeader);
            reduced.noalias() = matrix_at(in + kReducedHeader, rows, lobes) * bases[o].basis;
            c.work.direct.multiply_adds += std::uint64_t(reduced.size()) * lobes;
            return;
          }
          const DirectVertex d = direct_vertex(c.scene, o, v, c.projector, folded);
          count(c.work.direct, d);
          write_header(d, record);
          reduced = d.inner;
        },
        [&](std::size_t begin, std::size_t count) {
          first = (begin + step - 1) / step;
          const std::size_t end = std::min(in_layout.records, (begin + count + step - 1) / step);
          if (c.checkpoint) sampled = c.checkpoint->read("sample", o, in_layout, first, end - first);
        });
  }
}

TransferOrder load_order(const StageContext& c, const std::vector<ObjectLobeBasis>& bases, int bounce) {
  TransferOrder order;
  order.grey = bounce == 0;
  order.change.resize(bases.size());
  const Eigen::MatrixXf gram = c.projector.gram().cast<float>();
  for (std::size_t q = 0; q < bases.size(); ++q)
    for (std::size_t p = 0; p < bases.size(); ++p)
      order.change[q].push_back(bases[q].basis.transpose() * gram * bases[p].basis);
  for (std::size_t o = 0; o < c.scene.objects().size(); ++o) {
    const std::size_t rows = rows_of(c, o), rank = static_cast<std::size_t>(bases[o].basis.cols());
    std::vector<RgbTransfer> vertices(vertex_count(c, o));
    const RecordLayout layout = bounce == 0 ? reduced_layout(c, o, rank) : bounce_layout(c, o, rank);
    const std::size_t bytes = layout.record_bytes, header = bounce == 0 ? kReducedHeader : kBounceHeader;
    for_each_chunk(c, bounce == 0 ? std::string("direct") : bounce_stage(bounce), o, layout,
                   [&](std::size_t begin, std::size_t count, const char* records) {
#pragma omp parallel for schedule(static)  // each vertex's matrices: the copies are most of the load
                     for (std::size_t i = 0; i < count; ++i)
                       for (int ch = 0; ch < (bounce == 0 ? 1 : 3); ++ch)
                         vertices[begin + i][ch] =  // lobes x rows (TransferOrder)
                             matrix_at(records + i * bytes + header + ch * rows * rank * sizeof(float), rows, rank)
                                 .transpose();
                   },
                   true);
    order.objects.push_back(std::move(vertices));
  }
  return order;
}

void run_bounce_stage(const StageContext& c, const TransferOrder& previous, int bounce, int directions) {
  const std::vector<Vec3> dirs = fibonacci_sphere(directions);
  for (std::size_t o = 0; o < c.scene.objects().size(); ++o) {
    const std::size_t rank = static_cast<std::size_t>(previous.objects[o].front()[0].rows());
    run_chunks(c, bounce_stage(bounce), o, bounce_layout(c, o, rank),
               fmt::format("bounce {} of '{}'", bounce, c.scene.objects()[o].object->name),
               [&](std::size_t v, char* record) {
                 std::uint64_t rays = 0, multiply_adds = 0;
                 // In place: the record's floats are 4-byte aligned after its 8-byte header.
                 bounce_vertex(c.scene, previous, o, v, dirs, reinterpret_cast<float*>(record + kBounceHeader), rays,
                               &multiply_adds);
                 c.work.bounces.rays += rays;
                 c.work.bounces.multiply_adds += multiply_adds;
                 std::memcpy(record, &rays, 8);
               });
  }
}

ObjectFeatures object_features(const StageContext& c, std::size_t o, std::size_t rank, int first_order, int bounces) {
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
  const RecordLayout direct = reduced_layout(c, o, rank);
  const std::size_t reduced = direct.record_bytes;
  for_each_chunk(c, "direct", o, direct, [&](std::size_t begin, std::size_t count, const char* records) {
    for (std::size_t i = 0; i < count; ++i) {
      const char* record = records + i * reduced;
      out.direct_rays += read_value<std::uint64_t>(record);
      out.norm2 += read_value<double>(record + 8);
      out.residual2 += read_value<double>(record + 16);
      if (first_order == 0)
        for (int ch = 0; ch < 3; ++ch) add(begin + i, ch, record + kReducedHeader);
    }
  });
  const RecordLayout bounce = bounce_layout(c, o, rank);
  const std::size_t bytes = bounce.record_bytes;
  for (int b = std::max(1, first_order); b <= bounces; ++b)
    for_each_chunk(c, bounce_stage(b), o, bounce, [&](std::size_t begin, std::size_t count, const char* records) {
      for (std::size_t i = 0; i < count; ++i) {
        out.bounce_rays += read_value<std::uint64_t>(records + i * bytes);
        for (int ch = 0; ch < 3; ++ch)
          add(begin + i, ch, records + i * bytes + kBounceHeader + ch * per_channel * sizeof(float));
      }
    });
  return out;
}

}  // namespace brt
