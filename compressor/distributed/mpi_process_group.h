#pragma once
// brt-compress-mpi's processes: the ranks of MPI_COMM_WORLD. MPI's errors are returned
// (MPI_ERRORS_RETURN, not the default handler that ends the job without a word) and become
// brt::Error naming the call; a process that fails says its rank and the cause and stops
// the job (abort_job), so no process waits for ever on one that is gone.
#include "compressor/distributed/process_group.h"

namespace brt {

class MpiProcessGroup : public ProcessGroup {
 public:
  MpiProcessGroup(int* argc, char*** argv);  // MPI_Init
  ~MpiProcessGroup() override;               // MPI_Finalize
  MpiProcessGroup(const MpiProcessGroup&) = delete;
  MpiProcessGroup& operator=(const MpiProcessGroup&) = delete;

  int index() const override { return index_; }
  int count() const override { return count_; }
  void broadcast(std::vector<char>& bytes) override;
  std::vector<std::vector<char>> gather(std::vector<char> bytes) override;
  // Ends every process of the job with `code` (MPI_Abort).
  [[noreturn]] void abort_job(int code);

 private:
  int index_ = 0, count_ = 1;
};

}  // namespace brt
