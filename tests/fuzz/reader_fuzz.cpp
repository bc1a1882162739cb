// Seeded mutation fuzzing of every reader of user files: .brt assets (lighting, tensor,
// material, transfer: read and then used as a renderer uses them), .npy, DFMF .btf, scene
// JSON, dataset manifests, OBJ and PLY meshes, and a transfer checkpoint's records on
// --resume. Each reader starts from a valid file made here, and gets mutated copies (bit
// flips, random bytes, boundary values, deleted and duplicated runs, truncation). Every
// input must either be read or be refused with brt::Error; anything else (another
// exception, a crash, a sanitizer report) fails. (Report configs are fuzzed in Python:
// tests/fuzz/config_fuzz.py.)
//
//   reader_fuzz [--iterations N] [--seed S] [--reader NAME]
//
// ctest runs a short pass of every reader; scripts/fuzz.sh builds it with ASan and UBSan
// and runs 100000 inputs per reader.
#include <fcntl.h>
#include <unistd.h>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <zlib.h>

#include <nlohmann/json.hpp>

#include "compressor/dataset/dataset.h"
#include "compressor/dataset/importers.h"
#include "compressor/transfer/transfer_checkpoint.h"
#include "core/asset/lighting_asset.h"
#include "core/asset/material_asset.h"
#include "core/asset/tensor_asset.h"
#include "core/asset/transfer_asset.h"
#include "core/geometry/mesh_io.h"
#include "core/image/image_io.h"
#include "core/math/random.h"
#include "core/meso/material_evaluation.h"
#include "core/runtime/vertex_radiance.h"
#include "core/scene/scene.h"
#include "core/tensor/npy.h"
#include "core/util/error.h"
#include "core/util/progress.h"
#include "tests/support/dfmf_file.h"
#include "tests/support/synthetic_tensor.h"

namespace brt {
namespace {

namespace fs = std::filesystem;
using Bytes = std::string;

Bytes file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void write_bytes(const std::string& path, const Bytes& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

// One mutation of `seed`: 1 to 8 edits of random kinds.
Bytes mutate(const Bytes& seed, SplitMix64& rng) {
  Bytes b = seed;
  auto pick = [&](std::size_t n) { return static_cast<std::size_t>(rng.uniform() * n); };
  const int edits = 1 + static_cast<int>(pick(8));
  for (int e = 0; e < edits && !b.empty(); ++e) {
    const std::size_t at = pick(b.size());
    switch (pick(6)) {
      case 0:  // bit flip
        b[at] = static_cast<char>(b[at] ^ (1 << pick(8)));
        break;
      case 1:  // random byte
        b[at] = static_cast<char>(pick(256));
        break;
      case 2: {  // boundary value of 4 bytes: 0, -1, INT_MAX, a huge count
        static const std::uint32_t values[] = {0u, 0xffffffffu, 0x7fffffffu, 0x40000000u, 20000u};
        const std::uint32_t v = values[pick(5)];
        if (at + 4 <= b.size()) std::memcpy(&b[at], &v, 4);
        break;
      }
      case 3:  // delete a run
        b.erase(at, 1 + pick(std::min<std::size_t>(64, b.size() - at)));
        break;
      case 4:  // duplicate a run
        b.insert(at, b.substr(at, 1 + pick(64)));
        break;
      default:  // truncate
        b.resize(at);
        break;
    }
  }
  return b;
}

// A material of 2 lights x 2 views x 2 x 2 texels with a VOTF, both CTA of 2 clusters.
MaterialAsset small_material() {
  MaterialAsset m;
  m.lights = {{0, 1, 0}, normalized({1, 1, 0})};
  m.views = {{0, 1, 0}, normalized({0, 1, 1})};
  m.width = m.height = 2;
  auto model = [](std::vector<std::size_t> shape, std::size_t mode) {
    const std::vector<std::size_t> ranks(shape.size(), 1);
    ClusteredTucker c;
    c.method = TensorMethod::Cta;
    c.shape = shape;
    c.mode = mode;
    TuckerCluster cluster{Tensor(ranks), std::vector<Factor>(shape.size())};
    cluster.core[0] = 1;
    for (std::size_t k = 0; k < shape.size(); ++k)
      if (k != mode) cluster.factors[k] = {shape[k], 1, std::vector<float>(shape[k], 0.5f)};
    c.clusters = {cluster, cluster};
    for (std::size_t s = 0; s < shape[mode]; ++s) {
      c.term_begin.push_back(static_cast<std::uint32_t>(s));
      c.term_cluster.push_back(static_cast<std::uint32_t>(s % 2));
      c.term_offset.push_back(static_cast<std::uint32_t>(s));
      c.coefficients.push_back(1.0f + float(s));
    }
    c.term_begin.push_back(static_cast<std::uint32_t>(shape[mode]));
    return c;
  };
  m.btf.model = model({2, 2, 2, 2, 3}, 1);
  TensorAsset votf;
  votf.model = model({2, 2, 2}, 0);
  m.votf = votf;
  return m;
}

// A transfer of one Lambert object of two vertices on the 12 lobes of level 0.
TransferAsset small_transfer() {
  TransferAsset t;
  t.srbf_level = 0;
  t.srbf_bandwidth = 2;
  TransferObjectAsset o;
  o.name = "plane";
  o.vertex_count = 2;
  o.material = "lambert";
  o.light_basis_offsets = {0};
  o.light_basis_size = 1;
  o.has_dependencies = true;
  o.albedo = {0.5, 0.5, 0.5};
  ClusteredTucker& m = o.model.model;
  m.method = TensorMethod::Cta;
  m.shape = {3, 12, 2};
  m.mode = 2;
  TuckerCluster cluster{Tensor({3, 12, 1}), std::vector<Factor>(3)};
  for (std::size_t i = 0; i < cluster.core.size(); ++i) cluster.core[i] = 0.1f * float(i % 5);
  cluster.factors[0] = {3, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1}};
  cluster.factors[1] = {12, 12, std::vector<float>(144, 0.0f)};
  for (int k = 0; k < 12; ++k) cluster.factors[1].values[13 * k] = 1;
  m.clusters = {cluster};
  m.term_begin = {0, 1, 2};
  m.term_cluster = {0, 0};
  m.term_offset = {0, 1};
  m.coefficients = {1, 2};
  t.objects = {o};
  return t;
}

// Standard error sent to /dev/null while in scope.
class QuietStderr {
 public:
  QuietStderr() : saved_(::dup(STDERR_FILENO)) {
    std::fflush(stderr);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, STDERR_FILENO);
    ::close(null);
  }
  ~QuietStderr() {
    std::fflush(stderr);
    ::dup2(saved_, STDERR_FILENO);
    ::close(saved_);
  }

 private:
  int saved_;
};

struct Target {
  Target(std::string n, std::string f, Bytes s, std::function<void(const std::string&)> r, bool c = false,
         std::shared_ptr<std::size_t> rec = nullptr)
      : name(std::move(n)),
        file(std::move(f)),
        seed(std::move(s)),
        read(std::move(r)),
        checksummed(c),
        recovered(std::move(rec)) {}
  std::string name;
  std::string file;                              // the path the reader reads
  Bytes seed;                                    // a valid file
  std::function<void(const std::string&)> read;  // throws brt::Error on refusal
  bool checksummed = false;                      // a .brt asset: see reseal
  // A reader that recovers instead of refusing (a checkpoint computes damaged chunks
  // again): how many inputs it found damaged.
  std::shared_ptr<std::size_t> recovered;
};

// Half the mutants of an asset get a valid checksum trailer again, so that the FlatBuffers
// verifier and the field checks behind the checksum are fuzzed too.
void reseal(Bytes& b) {
  if (b.size() >= 16 && b.compare(b.size() - 8, 4, "BRTC") == 0) b.resize(b.size() - 8);
  const auto crc =
      static_cast<std::uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(b.data()), static_cast<uInt>(b.size())));
  b += "BRTC";
  for (int i = 0; i < 4; ++i) b += static_cast<char>(crc >> (8 * i));
}

// A transfer checkpoint resumed: a record file of 5 records of (1 counter, 1 sum, 4 floats)
// written in chunks of 2, mutated; resuming checks it, keeps what is intact and reads it.
Target checkpoint_target(const fs::path& dir) {
  const RecordLayout layout{8 + 8 + 16, 1, 1, 5};
  const std::string output = (dir / "t.brt").string();
  const nlohmann::json settings = {{"fuzz", 1}};
  {
    std::filesystem::remove_all(output + ".checkpoint");
    TransferCheckpoint c(output, settings, false, "fuzz", 2);
    for (std::size_t first = 0; first < 5; first += 2) {
      const std::size_t count = std::min<std::size_t>(2, 5 - first);
      std::vector<char> records(count * layout.record_bytes, 0);
      for (std::size_t i = 0; i < records.size(); ++i) records[i] = static_cast<char>((i % 7 == 3) ? 0x3f : 0);
      c.append("direct", 0, layout, records, count);
    }
  }
  const std::string records = output + ".checkpoint/direct-0.bin", state = output + ".checkpoint/state.json";
  const Bytes state_seed = file_bytes(state);
  auto recovered = std::make_shared<std::size_t>(0);
  return Target(
      "records", records, file_bytes(records),
      [output, settings, layout, state, state_seed, recovered](const std::string&) {
        write_bytes(state, state_seed);  // each input resumes the same progress
        const QuietStderr quiet;         // the warnings of every recomputed chunk
        TransferCheckpoint c(output, settings, true, "fuzz", 2);
        const std::size_t done = c.done("direct", 0, layout);
        if (done > layout.records) throw std::logic_error("more records complete than the stage has");
        if (done < layout.records) ++*recovered;
        if (done > 0) c.read("direct", 0, layout, 0, done);
        // What was dropped is computed again: the checkpoint must take it.
        std::vector<char> again(std::min<std::size_t>(2, layout.records - std::min(done, layout.records)) *
                                layout.record_bytes);
        if (!again.empty()) c.append("direct", 0, layout, again, again.size() / layout.record_bytes);
      },
      false, recovered);
}

std::vector<Target> make_targets(const fs::path& dir) {
  std::vector<Target> targets;
  const Provenance provenance = make_provenance(0, nullptr, {{"fuzz", "seed"}});
  {
    LightingAsset l;
    l.basis = LobeBasis::Hybrid;
    l.icosphere_level = 0;
    l.free_lobes = 1;
    l.lobes = {{{0, 1, 0}, 5, {1, 2, 3}}, {{1, 0, 0}, 5e4, {1e5, 1e5, 1e5}}};
    write_lighting_asset((dir / "seed_l.brt").string(), l, provenance);
    targets.push_back({"lighting", (dir / "l.brt").string(), file_bytes((dir / "seed_l.brt").string()),
                       [](const std::string& p) { read_lighting_asset(p); }, true});
  }
  {
    TensorAsset t;
    t.model = test::small_cta_model();
    // A second cluster and a K-CTA slice with two terms, for the term bookkeeping.
    ClusteredTucker& m = t.model;
    m.method = TensorMethod::Kcta;
    m.clusters.push_back(m.clusters[0]);
    m.term_begin = {0, 2, 3};
    m.term_cluster = {0, 1, 1};
    m.term_offset = {0, 1, 2};
    m.coefficients = {1, -1, 0.5};
    write_tensor_asset((dir / "seed_t.brt").string(), t, provenance);
    targets.push_back({"tensor", (dir / "t.brt").string(), file_bytes((dir / "seed_t.brt").string()),
                       [](const std::string& p) { reconstruct(read_tensor_asset(p).model); }, true});
  }
  {
    write_material_asset((dir / "seed_m.brt").string(), small_material(), provenance);
    targets.push_back({"material", (dir / "m.brt").string(), file_bytes((dir / "seed_m.brt").string()),
                       [](const std::string& p) { MaterialEvaluator evaluator(read_material_asset(p)); }, true});
  }
  {
    write_transfer_asset((dir / "seed_x.brt").string(), small_transfer(), provenance);
    targets.push_back({"transfer", (dir / "x.brt").string(), file_bytes((dir / "seed_x.brt").string()),
                       [](const std::string& p) {
                         const TransferAsset t = read_transfer_asset(p);
                         for (std::size_t o = 0; o < t.objects.size(); ++o)
                           VertexRadiance(t, o).relight({{{0, 1, 0}, 4, {1, 1, 1}}});
                       },
                       true});
  }
  {
    const Bytes obj =
        "mtllib none.mtl\nv -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nvt 0 0\nvt 1 0\nvt 1 1\nvn 0 1 0\n"
        "f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/2/1\n";
    targets.push_back({"obj", (dir / "m.obj").string(), obj, [](const std::string& p) { load_mesh(p); }});
    const Bytes header =
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
    targets.push_back({"ply", (dir / "m.ply").string(), header + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n4 0 2 3 1\n",
                       [](const std::string& p) { load_mesh(p); }});
    Bytes binary =
        "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
        "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    const float xyz[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    binary.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
    const std::int32_t face[3] = {0, 1, 2};
    binary += '\3';
    binary.append(reinterpret_cast<const char*>(face), sizeof face);
    targets.push_back({"ply-bin", (dir / "b.ply").string(), binary, [](const std::string& p) { load_mesh(p); }});
  }
  targets.push_back(checkpoint_target(dir));
  {
    write_npy(test::random_tucker({4, 3, 2}, {2, 2, 2}, 1), (dir / "seed.npy").string());
    targets.push_back({"npy", (dir / "x.npy").string(), file_bytes((dir / "seed.npy").string()),
                       [](const std::string& p) { read_npy(p); }});
  }
  {
    std::vector<std::vector<float>> u, sxv;
    targets.push_back(
        {"dfmf", (dir / "x.btf").string(), test::dfmf_file(4, u, sxv), [](const std::string& p) { import_dfmf(p); }});
  }
  {
    std::ofstream((dir / "quad.obj").string())
        << "v -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nvt 0 0\nf 1/1 2/1 3/1\nf 1 3 4\n";
    const Bytes scene = R"({"camera": {"eye": [0, 2, 3], "look_at": [0, 0, 0], "fov": 40, "resolution": [8, 6]},
      "environment": {"color": [0.5, 0.5, 0.5], "rotation": 30},
      "lights": [{"type": "point", "position": [0, 2, 0], "intensity": [1, 1, 1]}],
      "materials": {"m": {"type": "lambert", "albedo": [0.5, 0.5, 0.5]}},
      "objects": [{"mesh": "quad.obj", "material": "m", "transform": {"scale": 2, "rotate": [0, 30, 0]}},
                  {"meso": {"tile": "quad.obj", "period": [2, 2], "repeat": [2, 2]}, "material": "m"}],
      "integrator": {"max_depth": 4, "rr_depth": 2}})";
    targets.push_back({"scene", (dir / "s.json").string(), scene, [](const std::string& p) { load_scene(p); }});
  }
  {
    MesoDataset d;
    d.width = d.height = 2;
    d.views = {direction_from_degrees(0, 0)};
    d.lights = {direction_from_degrees(0, 0), direction_from_degrees(30, 90)};
    d.btf.assign(2, Image(2, 2));
    d.votf = {{1, -1, 2, 0.5}};
    d.units = "test";
    d.generation = {{"source", "fuzz"}};
    write_dataset(d, (dir / "dataset").string());
    const std::string manifest = (dir / "dataset" / "manifest.json").string();
    targets.push_back({"manifest", manifest, file_bytes(manifest),
                       [dir](const std::string&) { read_dataset((dir / "dataset").string()); }});
  }
  return targets;
}

struct Counts {
  std::size_t read = 0, refused = 0, failed = 0;
};

Counts fuzz(const Target& t, std::size_t iterations, std::uint64_t seed) {
  SplitMix64 rng{seed ^ std::hash<std::string>{}(t.name)};
  Counts c;
  for (std::size_t i = 0; i < iterations; ++i) {
    Bytes input = i == 0 ? t.seed : mutate(t.seed, rng);
    if (t.checksummed && i % 2 == 1) reseal(input);
    write_bytes(t.file, input);
    try {
      t.read(t.file);
      ++c.read;
    } catch (const Error&) {
      ++c.refused;
    } catch (const std::exception& e) {
      ++c.failed;
      const std::string kept = t.file + fmt::format(".failure{}", c.failed);
      write_bytes(kept, input);
      fmt::print(stderr, "{}: input {} escaped as {} (kept as {})\n", t.name, i, e.what(), kept);
    }
  }
  return c;
}

}  // namespace
}  // namespace brt

int main(int argc, char** argv) {
  std::size_t iterations = 2000;
  std::uint64_t seed = 1;
  std::string only;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--iterations")
      iterations = std::stoull(argv[i + 1]);
    else if (key == "--seed")
      seed = std::stoull(argv[i + 1]);
    else if (key == "--reader")
      only = argv[i + 1];
  }
  brt::Progress::set_enabled(false);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / fmt::format("brt-fuzz-{}", ::getpid());
  std::filesystem::create_directories(dir);
  int status = 0;
  std::size_t total = 0;
  for (const brt::Target& t : brt::make_targets(dir)) {
    if (!only.empty() && t.name != only) continue;
    const brt::Counts c = brt::fuzz(t, iterations, seed);
    total += c.read + c.refused + c.failed;
    if (t.recovered) {
      fmt::print("{:<9} {} inputs: {} resumed, {} of them damaged and computed again, {} failed\n", t.name, iterations,
                 c.read, *t.recovered, c.failed);
      if (c.failed > 0 || c.read != iterations || *t.recovered == 0) status = 1;
      continue;
    }
    fmt::print("{:<9} {} inputs: {} read, {} refused with a message, {} failed\n", t.name, iterations, c.read,
               c.refused, c.failed);
    // The seed itself must be read, and mutations must be refused at least sometimes.
    if (c.failed > 0 || c.read == 0 || c.refused == 0) status = 1;
  }
  std::filesystem::remove_all(dir);
  fmt::print("{} mutated inputs: {}\n", total, status == 0 ? "every one read or refused with a message" : "FAILURES");
  return status;
}
