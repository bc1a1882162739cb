#include "core/meso/material_evaluation.h"

#include <algorithm>

namespace brt {

MaterialEvaluator::MaterialEvaluator(const MaterialAsset& material, std::size_t table_limit_bytes)
    : m_(material),
      views_(material.views),
      basis_(material),
      weights_(material, basis_, table_limit_bytes),
      votf_(material, table_limit_bytes),
      lit_from_below_(std::any_of(material.lights.begin(), material.lights.end(), [](Vec3 l) { return l.y < 0; })),
      seen_from_below_(std::any_of(material.views.begin(), material.views.end(), [](Vec3 v) { return v.y < 0; })) {}

Rgb MaterialEvaluator::located_btf(Vec3 light, const DirectionWeights& view, double s, double t,
                                   EvaluationScratch& scratch) const {
  // The factored form, light basis . light weights: the same interpolation of the same
  // model (it is linear in the light factor), one table lookup per view sample and texel
  // instead of 36 reconstructions (the path tracer's bi-scale mode evaluates it per vertex).
  scratch.basis.resize(basis_.size());
  basis_.evaluate(light, scratch.basis.data());
  return weights_.btf(scratch.basis.data(), view, s, t, scratch);
}

Rgb MaterialEvaluator::shaded_btf(Vec3 light, const DirectionWeights& view, double s, double t,
                                  EvaluationScratch& scratch) const {
  if (scratch.groups == 0) return located_btf(light, view, s, t, scratch);
  return weights_.shaded_btf(light, scratch);
}

}  // namespace brt
