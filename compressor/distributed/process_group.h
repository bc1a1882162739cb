#pragma once
// The processes one `brt-compress transfer` runs on (README, "On several processes"): this
// one alone (brt-compress), or the ranks of an MPI job (brt-compress-mpi under mpirun,
// mpi_process_group.cpp). Process 0 owns the checkpoint, the lobe bases and the output;
// every process traces its share of each stage's chunks and codes its share of each
// coding (vertex_clusters.h). The records of a chunk are the same whichever process
// computes them, and process 0 appends them in chunk order, so the asset does not depend on
// the process count or on which process finishes first.
// Every exchange is a collective call made by all processes in the same order; the bytes
// each moves are counted for brt_transfer_bench and the run's sidecar.
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace brt {

class ProcessGroup {
 public:
  virtual ~ProcessGroup() = default;
  virtual int index() const { return 0; }
  virtual int count() const { return 1; }
  bool leads() const { return index() == 0; }
  // Process 0's bytes, on every process (resized to fit).
  virtual void broadcast(std::vector<char>& bytes) { (void)bytes; }
  // Every process's bytes in process order, on process 0 (empty elsewhere).
  virtual std::vector<std::vector<char>> gather(std::vector<char> bytes) { return just(std::move(bytes)); }
  // Bytes this process sent and received so far.
  std::uint64_t moved() const { return moved_; }

  // Process 0's value of a size, on every process.
  std::size_t broadcast_size(std::size_t value);
  // Every process's bytes in process order, on every process (a gather, then a broadcast).
  std::vector<std::vector<char>> all_gather(std::vector<char> bytes);

 protected:
  // A list of one, moved in (a braced list would copy it: a chunk of records is hundreds of MB).
  static std::vector<std::vector<char>> just(std::vector<char> bytes) {
    std::vector<std::vector<char>> one(1);
    one[0] = std::move(bytes);
    return one;
  }
  std::uint64_t moved_ = 0;
};

// This process alone: brt-compress.
ProcessGroup& single_process();

// Plain values (and dense Eigen matrices, with their shape) into and out of the bytes
// processes exchange.
struct ByteWriter {
  std::vector<char> bytes;
  template <typename T>
  void put(const T* data, std::size_t count) {
    const char* p = reinterpret_cast<const char*>(data);
    bytes.insert(bytes.end(), p, p + count * sizeof(T));
  }
  template <typename T>
  void put(const T& value) {
    put(&value, 1);
  }
  // A block or expression is evaluated first: its data() need not be contiguous.
  template <typename Matrix>
  void put_matrix(const Matrix& m) {
    if constexpr (!std::is_same_v<Matrix, typename Matrix::PlainObject>) {
      put_matrix(typename Matrix::PlainObject(m));
    } else {
      put(std::int64_t(m.rows()));
      put(std::int64_t(m.cols()));
      put(m.data(), std::size_t(m.size()));
    }
  }
};
struct ByteReader {
  const std::vector<char>& bytes;
  std::size_t at = 0;
  template <typename T>
  void get(T* data, std::size_t count) {
    std::memcpy(data, bytes.data() + at, count * sizeof(T));
    at += count * sizeof(T);
  }
  template <typename T>
  T get() {
    T value;
    get(&value, 1);
    return value;
  }
  template <typename Matrix>
  Matrix get_matrix() {
    const auto rows = get<std::int64_t>(), cols = get<std::int64_t>();
    Matrix m(rows, cols);
    get(m.data(), std::size_t(m.size()));
    return m;
  }
};

}  // namespace brt
