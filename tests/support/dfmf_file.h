#pragma once
// A small DFMF (Bonn UBO2014) BTF file with known factors, written as the format describes
// (3 lights x 2 views, kDfmfWidth x kDfmfHeight texels, 2 components per channel): the
// importer's tests and the reader fuzzer start from it.
#include <string>
#include <vector>

namespace brt::test {

constexpr int kDfmfWidth = 6, kDfmfHeight = 4;

// The file's bytes; u and sxv receive the factors per channel (row-major, 2 components).
// scalar_size 4 writes floats, 2 halves.
std::string dfmf_file(int scalar_size, std::vector<std::vector<float>>& u, std::vector<std::vector<float>>& sxv);

}  // namespace brt::test
