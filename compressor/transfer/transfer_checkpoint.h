#pragma once
// The checkpoint of a transfer run (README, "brt-compress transfer"): the folder
// OUTPUT.checkpoint/ beside the output, holding
//   settings.json        what the result depends on: the settings, the tool version, CRC-32s
//                        of the scene file, every mesh and every material asset;
//   state.json           how many vertices of each stage and object are complete;
//   STAGE-OBJECT.bin     one fixed-size record per completed vertex, in vertex order.
// It is also the run's scratch file: the raw direct transfer (light basis rows x all lobes
// per vertex) lives there, never whole in memory. Records are appended a chunk at a time,
// flushed to disk, and only then counted in state.json (replaced atomically), so a run
// killed at any moment leaves a consistent checkpoint. An interrupted run keeps the folder
// and says how to resume; --resume refuses it when the settings differ and a fresh run
// refuses to start over one; a completed run removes it.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace brt {

class TransferCheckpoint {
 public:
  // Opens (resume) or creates the checkpoint of `output`; throws brt::Error when resuming
  // without a checkpoint, with different settings, or starting afresh over an existing one.
  TransferCheckpoint(const std::string& output, const nlohmann::json& settings, bool resume,
                     const std::string& resume_command);

  const std::string& folder() const { return folder_; }
  // Vertices of `stage` complete for object `object`.
  std::size_t done(const std::string& stage, std::size_t object) const;
  // Appends the records of the next `vertices` vertices and counts them as complete.
  void append(const std::string& stage, std::size_t object, const std::vector<char>& records, std::size_t vertices);
  // Records [first, first + count) of a stage, each `record_bytes` long.
  std::vector<char> read(const std::string& stage, std::size_t object, std::size_t first, std::size_t count,
                         std::size_t record_bytes) const;
  // After the output is written: the checkpoint is no longer needed.
  void remove();

 private:
  std::string records_path(const std::string& stage, std::size_t object) const;
  void write_state() const;

  std::string folder_;
  std::map<std::string, std::size_t> done_;  // "stage/object" -> vertices
  int chunks_written_ = 0, interrupt_after_ = 0;
};

}  // namespace brt
