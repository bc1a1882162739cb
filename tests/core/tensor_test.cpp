// The tensor type and its operations, .npy files, and the clustered Tucker model's element,
// fibre and slice reconstruction against the full reconstruction.
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "core/tensor/clustered_tucker.h"
#include "core/tensor/npy.h"
#include "core/tensor/tensor_ops.h"
#include "core/util/atomic_file.h"
#include "tests/support/error_of.h"
#include "tests/support/temp_dir.h"

namespace brt {
namespace {

using test::error_of;

Tensor counting_tensor(const std::vector<std::size_t>& shape) {
  Tensor x(shape);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<float>(i % 97) - 40.0f;
  return x;
}

TEST(Tensor, OffsetsAreCOrder) {
  const Tensor x({2, 3, 4});
  const std::size_t index[] = {1, 2, 3};
  EXPECT_EQ(x.offset(index), 1u * 12 + 2 * 4 + 3);
  EXPECT_EQ(x.outer(1), 2u);
  EXPECT_EQ(x.inner(1), 4u);
  EXPECT_NE(error_of([] { Tensor({1, 2, 3, 4, 5, 6}); }).find("expected order 1..5"), std::string::npos);
  EXPECT_NE(error_of([] { Tensor({3, 0}); }).find("at least 1"), std::string::npos);
}

TEST(Tensor, UnfoldFoldAndModeProductAgreeWithTheDefinition) {
  const Tensor x = counting_tensor({3, 4, 5, 2});
  std::mt19937 rng(2);
  std::normal_distribution<double> normal;
  for (int mode = 0; mode < 4; ++mode) {
    const Eigen::MatrixXd unfolded = unfold(x, mode);
    const Tensor back = fold(unfolded, mode, x.shape());
    for (std::size_t i = 0; i < x.size(); ++i) ASSERT_EQ(back[i], x[i]);
    Eigen::MatrixXd m(6, x.dim(mode));
    for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = normal(rng);
    // The n-mode product is the matrix product of the unfolding.
    const Tensor y = mode_product(x, m, mode);
    std::vector<std::size_t> shape = x.shape();
    shape[mode] = 6;
    const Tensor expected = fold(m * unfolded, mode, shape);
    for (std::size_t i = 0; i < y.size(); ++i) ASSERT_NEAR(y[i], expected[i], 1e-4);
    const Eigen::MatrixXd gram = mode_gram(x, mode);
    EXPECT_LT((gram - unfolded * unfolded.transpose()).cwiseAbs().maxCoeff(), 1e-6 * gram.cwiseAbs().maxCoeff());
  }
  EXPECT_NE(error_of([&] { mode_product(x, Eigen::MatrixXd(2, 7), 1); }).find("columns"), std::string::npos);
}

TEST(Npy, RoundTripsAndRefusesMalformedFiles) {
  test::TempDir dir;
  const Tensor x = counting_tensor({3, 5, 2});
  write_npy(x, dir.path("x.npy"));
  const Tensor back = read_npy(dir.path("x.npy"));
  EXPECT_EQ(back.shape(), x.shape());
  for (std::size_t i = 0; i < x.size(); ++i) ASSERT_EQ(back[i], x[i]);
  const std::vector<std::uint8_t> bytes = read_whole_file(dir.path("x.npy"));
  EXPECT_EQ((bytes.size() - x.size() * 4) % 64, 0u);  // data aligned as NumPy does
  const Tensor one = counting_tensor({7});
  write_npy(one, dir.path("one.npy"));
  EXPECT_EQ(read_npy(dir.path("one.npy")).shape(), one.shape());

  auto with_header = [&](const std::string& name, const std::string& header, std::size_t data_bytes) {
    std::string h = header;
    h.append((64 - (10 + h.size() + 1) % 64) % 64, ' ');
    h += '\n';
    std::ofstream f(dir.path(name), std::ios::binary);
    f.write("\x93NUMPY\x01\x00", 8);
    const char length[2] = {static_cast<char>(h.size() & 0xff), static_cast<char>(h.size() >> 8)};
    f.write(length, 2);
    f << h << std::string(data_bytes, '\0');
    return dir.path(name);
  };
  // float64 is read and converted.
  const std::string f8 = with_header("f8.npy", "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }", 48);
  EXPECT_EQ(read_npy(f8).shape(), (std::vector<std::size_t>{2, 3}));
  const struct {
    const char* header;
    std::size_t data_bytes;
    const char* expected;
  } refused[] = {
      {"{'descr': '<f4', 'fortran_order': True, 'shape': (2, 3), }", 24, "Fortran order"},
      {"{'descr': '<i4', 'fortran_order': False, 'shape': (2, 3), }", 24, "dtype '<i4'"},
      {"{'descr': '>f4', 'fortran_order': False, 'shape': (2, 3), }", 24, "dtype '>f4'"},
      {"{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }", 20, "data is 20 bytes"},
      {"{'descr': '<f4', 'shape': (2, 3), }", 24, "malformed .npy header"},
      {"{'descr': '<f4', 'fortran_order': False, 'shape': (), }", 4, "order 0"},
      {"{'descr': '<f4', 'fortran_order': False, 'shape': (4294967296, 4294967296), }", 24, "larger than any file"},
      {"{'descr': '<f4', 'fortran_order': False, 'shape': (99999999999999999999999, 2), }", 24, "is too large"},
  };
  for (const auto& r : refused) {
    const std::string path = with_header("bad.npy", r.header, r.data_bytes);
    EXPECT_NE(error_of([&] { read_npy(path); }).find(r.expected), std::string::npos) << r.header;
  }
  std::ofstream(dir.path("text.npy")) << "hello";
  EXPECT_NE(error_of([&] { read_npy(dir.path("text.npy")); }).find("not a .npy file"), std::string::npos);
  for (std::size_t cut : {5ul, 9ul, 40ul, bytes.size() - 1}) {
    std::ofstream(dir.path("cut.npy"), std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), cut);
    EXPECT_NE(error_of([&] { read_npy(dir.path("cut.npy")); }), "") << cut;
  }
}

// Two clusters along mode 1 of a 3 x 4 x 5 tensor, one slice with two terms.
ClusteredTucker small_model() {
  std::mt19937 rng(9);
  std::normal_distribution<float> normal;
  ClusteredTucker m;
  m.method = TensorMethod::Kcta;
  m.shape = {3, 4, 5};
  m.mode = 1;
  const std::vector<std::vector<std::size_t>> ranks = {{2, 2, 3}, {3, 1, 2}};
  for (const auto& r : ranks) {
    TuckerCluster c{Tensor(r), std::vector<Factor>(3)};
    for (std::size_t i = 0; i < c.core.size(); ++i) c.core[i] = normal(rng);
    for (int mode : {0, 2}) {
      Factor& f = c.factors[mode];
      f.rows = m.shape[mode];
      f.cols = r[mode];
      for (std::size_t i = 0; i < f.rows * f.cols; ++i) f.values.push_back(normal(rng));
    }
    m.clusters.push_back(std::move(c));
  }
  const std::vector<std::vector<int>> terms = {{0}, {1}, {0, 1}, {1}};
  for (const auto& slice : terms) {
    m.term_begin.push_back(static_cast<std::uint32_t>(m.term_cluster.size()));
    for (const int c : slice) {
      m.term_cluster.push_back(c);
      m.term_offset.push_back(static_cast<std::uint32_t>(m.coefficients.size()));
      for (std::size_t r = 0; r < m.clusters[c].core.dim(1); ++r) m.coefficients.push_back(normal(rng));
    }
  }
  m.term_begin.push_back(static_cast<std::uint32_t>(m.term_cluster.size()));
  return m;
}

TEST(ClusteredTucker, ElementFibreAndSliceAgreeWithTheFullReconstruction) {
  const ClusteredTucker m = small_model();
  check_model(m, "test");
  const Tensor full = reconstruct(m);
  // The full reconstruction against a direct evaluation of the definition.
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t s = 0; s < 4; ++s)
      for (std::size_t k = 0; k < 5; ++k) {
        double expected = 0;
        for (std::uint32_t t = m.term_begin[s]; t < m.term_begin[s + 1]; ++t) {
          const TuckerCluster& c = m.clusters[m.term_cluster[t]];
          for (std::size_t a = 0; a < c.core.dim(0); ++a)
            for (std::size_t b = 0; b < c.core.dim(1); ++b)
              for (std::size_t d = 0; d < c.core.dim(2); ++d)
                expected += double(c.core[(a * c.core.dim(1) + b) * c.core.dim(2) + d]) * c.factors[0].row(i)[a] *
                            m.coefficients[m.term_offset[t] + b] * c.factors[2].row(k)[d];
        }
        const std::size_t index[] = {i, s, k};
        EXPECT_NEAR(full[full.offset(index)], expected, 1e-5);
      }
  std::vector<double> scratch(reconstruction_scratch_size(m));
  for (std::size_t i = 0; i < full.size(); ++i) {
    const std::size_t index[] = {i / 20, i / 5 % 4, i % 5};
    EXPECT_NEAR(reconstruct_element(m, index, scratch.data()), full[i], 1e-5);
  }
  for (int fibre_mode = 0; fibre_mode < 3; ++fibre_mode) {
    const std::size_t index[] = {2, 2, 4};
    std::vector<float> fibre(m.shape[fibre_mode]);
    reconstruct_fibre(m, index, fibre_mode, fibre.data(), scratch.data());
    for (std::size_t j = 0; j < fibre.size(); ++j) {
      std::size_t at[] = {2, 2, 4};
      at[fibre_mode] = j;
      EXPECT_NEAR(fibre[j], full[full.offset(at)], 1e-5) << "fibre mode " << fibre_mode;
    }
  }
  const Tensor slice = reconstruct_slice(m, 2);
  ASSERT_EQ(slice.shape(), (std::vector<std::size_t>{3, 5}));
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t k = 0; k < 5; ++k) {
      const std::size_t at[] = {i, 2, k};
      EXPECT_NEAR(slice[i * 5 + k], full[full.offset(at)], 1e-5);
    }
  // Slice 2 has two terms: the cost bound is that of both clusters' cores.
  EXPECT_EQ(element_multiply_adds(m), (12 + 4 + 2) + (6 + 3 + 3));
}

TEST(ClusteredTucker, InconsistentModelsAreRefused) {
  ClusteredTucker m = small_model();
  m.term_cluster[1] = 7;
  EXPECT_NE(error_of([&] { check_model(m, "f.brt"); }).find("term_cluster[1] = 7"), std::string::npos);
  m = small_model();
  m.clusters[1].factors[2].rows = 6;
  EXPECT_NE(error_of([&] { check_model(m, "f.brt"); }).find("clusters[1].factors[2]"), std::string::npos);
  m = small_model();
  m.term_offset.back() = 1000;
  EXPECT_NE(error_of([&] { check_model(m, "f.brt"); }).find("runs past"), std::string::npos);
  m = small_model();
  m.term_begin.pop_back();
  EXPECT_NE(error_of([&] { check_model(m, "f.brt"); }).find("term_begin"), std::string::npos);
}

}  // namespace
}  // namespace brt
