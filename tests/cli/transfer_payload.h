#pragma once
// Two transfer assets compared value for value, for the tests that make one transfer in two
// ways (threads, resumed runs, one K-CTA run against three, one process against several).
#include <gtest/gtest.h>

#include <algorithm>

#include "core/asset/transfer_asset.h"

namespace brt::test {

// Everything but the provenance (its time and command line differ between runs).
inline void expect_same_payload(const TransferAsset& t, const TransferAsset& t1) {
  ASSERT_EQ(t.objects.size(), t1.objects.size());
  EXPECT_EQ(t.srbf_bandwidth, t1.srbf_bandwidth);
  for (std::size_t o = 0; o < t.objects.size(); ++o) {
    const ClusteredTucker &a = t.objects[o].model.model, &b = t1.objects[o].model.model;
    EXPECT_EQ(a.coefficients, b.coefficients);
    EXPECT_EQ(a.term_cluster, b.term_cluster);
    ASSERT_EQ(a.clusters.size(), b.clusters.size());
    for (std::size_t c = 0; c < a.clusters.size(); ++c) {
      ASSERT_EQ(a.clusters[c].core.size(), b.clusters[c].core.size());
      EXPECT_TRUE(std::equal(a.clusters[c].core.data(), a.clusters[c].core.data() + a.clusters[c].core.size(),
                             b.clusters[c].core.data()));
      for (std::size_t m = 0; m < a.clusters[c].factors.size(); ++m)
        EXPECT_EQ(a.clusters[c].factors[m].values, b.clusters[c].factors[m].values);
    }
    EXPECT_EQ(t.objects[o].compression_error, t1.objects[o].compression_error);
    EXPECT_EQ(t.objects[o].projection_error, t1.objects[o].projection_error);
  }
}

}  // namespace brt::test
