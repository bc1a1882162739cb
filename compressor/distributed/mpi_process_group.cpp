#include "compressor/distributed/mpi_process_group.h"

#include <mpi.h>

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>

#include "core/util/error.h"

namespace brt {
namespace {

// MPI counts are ints: messages go in pieces of at most 1 GiB.
constexpr std::size_t kPiece = std::size_t(1) << 30;

void check(int code, const char* call) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw Error(fmt::format("{}: {}", call, std::string(text, std::size_t(length))));
}

template <typename Move>
void in_pieces(char* data, std::size_t bytes, Move move) {
  for (std::size_t at = 0; at < bytes; at += kPiece) move(data + at, int(std::min(kPiece, bytes - at)));
}

}  // namespace

MpiProcessGroup::MpiProcessGroup(int* argc, char*** argv) {
  check(MPI_Init(argc, argv), "MPI_Init");
  check(MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN), "MPI_Comm_set_errhandler");
  check(MPI_Comm_rank(MPI_COMM_WORLD, &index_), "MPI_Comm_rank");
  check(MPI_Comm_size(MPI_COMM_WORLD, &count_), "MPI_Comm_size");
}

MpiProcessGroup::~MpiProcessGroup() { MPI_Finalize(); }

void MpiProcessGroup::broadcast(std::vector<char>& bytes) {
  std::uint64_t size = bytes.size();
  check(MPI_Bcast(&size, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD), "MPI_Bcast");
  bytes.resize(size);
  in_pieces(bytes.data(), size, [](char* at, int n) { check(MPI_Bcast(at, n, MPI_BYTE, 0, MPI_COMM_WORLD), "MPI_Bcast"); });
  moved_ += size * std::uint64_t(count_ - 1);
}

std::vector<std::vector<char>> MpiProcessGroup::gather(std::vector<char> bytes) {
  std::uint64_t size = bytes.size();
  std::vector<std::uint64_t> sizes(static_cast<std::size_t>(index_ == 0 ? count_ : 0));
  check(MPI_Gather(&size, 1, MPI_UINT64_T, sizes.data(), 1, MPI_UINT64_T, 0, MPI_COMM_WORLD), "MPI_Gather");
  if (index_ != 0) {
    in_pieces(bytes.data(), size,
              [](char* at, int n) { check(MPI_Send(at, n, MPI_BYTE, 0, 0, MPI_COMM_WORLD), "MPI_Send"); });
    return {};
  }
  std::vector<std::vector<char>> all(static_cast<std::size_t>(count_));
  all[0] = std::move(bytes);
  for (int p = 1; p < count_; ++p) {  // in process order: the result does not depend on who finished first
    all[std::size_t(p)].resize(sizes[std::size_t(p)]);
    in_pieces(all[std::size_t(p)].data(), sizes[std::size_t(p)], [p](char* at, int n) {
      check(MPI_Recv(at, n, MPI_BYTE, p, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
    });
    moved_ += sizes[std::size_t(p)];
  }
  return all;
}

void MpiProcessGroup::abort_job(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);  // MPI_Abort does not return; should it, this process still ends
}

}  // namespace brt
