#include "compressor/mesh/subdivide.h"

#include <fmt/format.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>

#include <map>
#include <memory>

#include "core/util/error.h"

namespace brt {
namespace {

using namespace OpenSubdiv;

// The primvar OpenSubdiv interpolates: N floats.
template <int N>
struct Primvar {
  float v[N];
  void Clear(void* = nullptr) {
    for (float& x : v) x = 0;
  }
  void AddWithWeight(const Primvar& src, float weight) {
    for (int k = 0; k < N; ++k) v[k] += weight * src.v[k];
  }
};

template <int N>
std::vector<Primvar<N>> refine(const Far::TopologyRefiner& refiner, const std::vector<float>& base, int levels,
                               int channel) {
  const Far::PrimvarRefiner primvar(refiner);
  std::vector<Primvar<N>> current(base.size() / N);
  for (std::size_t i = 0; i < current.size(); ++i)
    for (int k = 0; k < N; ++k) current[i].v[k] = base[N * i + k];
  for (int level = 1; level <= levels; ++level) {
    const Far::TopologyLevel& l = refiner.GetLevel(level);
    std::vector<Primvar<N>> next(channel < 0 ? l.GetNumVertices() : l.GetNumFVarValues(channel));
    const Primvar<N>* src = current.data();
    Primvar<N>* dst = next.data();
    if (channel < 0)
      primvar.Interpolate(level, src, dst);
    else
      primvar.InterpolateFaceVarying(level, src, dst, channel);
    current.swap(next);
  }
  return current;
}

}  // namespace

TriangleMesh loop_subdivide(const SubdivisionInput& in, int levels, const std::string& source) {
  const TriangleMesh& m = in.mesh;
  using Descriptor = Far::TopologyDescriptor;
  std::vector<int> verts_per_face(m.triangle_count(), 3);
  std::vector<int> vertex_index(m.indices.begin(), m.indices.end());
  std::vector<int> uv_index(in.uv_index.begin(), in.uv_index.end());
  Descriptor desc;
  desc.numVertices = static_cast<int>(m.vertex_count());
  desc.numFaces = static_cast<int>(m.triangle_count());
  desc.numVertsPerFace = verts_per_face.data();
  desc.vertIndicesPerFace = vertex_index.data();
  Descriptor::FVarChannel channel;
  const bool with_uvs = !in.uv_index.empty();
  if (with_uvs) {
    channel.numValues = static_cast<int>(in.uvs.size() / 2);
    channel.valueIndices = uv_index.data();
    desc.numFVarChannels = 1;
    desc.fvarChannels = &channel;
  }
  Sdc::Options options;
  options.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
  options.SetFVarLinearInterpolation(Sdc::Options::FVAR_LINEAR_BOUNDARIES);
  std::unique_ptr<Far::TopologyRefiner> refiner(Far::TopologyRefinerFactory<Descriptor>::Create(
      desc, Far::TopologyRefinerFactory<Descriptor>::Options(Sdc::SCHEME_LOOP, options)));
  if (!refiner) throw Error(source + ": OpenSubdiv refused the mesh's topology for Loop subdivision");
  refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(levels));
  const auto positions = refine<3>(*refiner, m.positions, levels, -1);
  const auto uvs = with_uvs ? refine<2>(*refiner, in.uvs, levels, 0) : std::vector<Primvar<2>>{};
  const Far::TopologyLevel& last = refiner->GetLevel(levels);
  TriangleMesh out;
  out.material_names = m.material_names;
  std::map<std::pair<int, int>, std::uint32_t> vertex_of;  // (position, uv value) -> output vertex
  for (int f = 0; f < last.GetNumFaces(); ++f) {
    const Far::ConstIndexArray fv = last.GetFaceVertices(f);
    const Far::ConstIndexArray fuv = with_uvs ? last.GetFaceFVarValues(f, 0) : fv;
    if (fv.size() != 3) throw Error(fmt::format("{}: Loop subdivision made a {}-sided face", source, fv.size()));
    for (int k = 0; k < 3; ++k) {
      const auto key = std::make_pair(fv[k], with_uvs ? fuv[k] : 0);
      auto [it, added] = vertex_of.try_emplace(key, static_cast<std::uint32_t>(out.vertex_count()));
      if (added) {
        out.positions.insert(out.positions.end(), positions[fv[k]].v, positions[fv[k]].v + 3);
        if (with_uvs) out.uvs.insert(out.uvs.end(), uvs[fuv[k]].v, uvs[fuv[k]].v + 2);
      }
      out.indices.push_back(it->second);
    }
    if (!m.triangle_materials.empty()) {  // a child face keeps its base face's material
      int base = f;
      for (int level = levels; level > 0; --level) base = refiner->GetLevel(level).GetFaceParentFace(base);
      out.triangle_materials.push_back(m.triangle_materials[std::size_t(base)]);
    }
  }
  return out;
}

}  // namespace brt
