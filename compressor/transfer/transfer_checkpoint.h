#pragma once
// The checkpoint of a transfer run (README, "brt-compress transfer"): the folder
// OUTPUT.checkpoint/ beside the output, holding
//   settings.json        what the result depends on: the settings, the tool version, CRC-32s
//                        of the scene file, every mesh and every material asset;
//   state.json           per stage and object, how many records are complete and the CRC-32
//                        of each chunk of them;
//   STAGE-OBJECT.bin     a header (magic, layout version, the record layout, the stage's
//                        record count), then one fixed-size record per completed vertex.
// It is also the run's scratch file: the raw direct transfer (light basis rows x all lobes
// per vertex) lives there, never whole in memory. Records are appended a chunk at a time,
// flushed to disk, and only then counted in state.json (replaced atomically), so a run
// killed at any moment leaves a consistent checkpoint. An interrupted run keeps the folder
// and says how to resume; --resume refuses it when the settings differ and a fresh run
// refuses to start over one; a completed run removes it.
//
// Nothing read back is trusted: on --resume every stage's file is checked when the stage
// first asks for it (header against the layout the stage writes now, each chunk against
// its CRC-32, every value finite), and from the first chunk that fails the records are
// computed again, with a warning naming the file and why. Records are deterministic, so
// recomputed ones equal what was lost.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace brt {

// The records of one stage and object: `counters` leading u64 values, then `sums` f64
// values, then floats up to `record_bytes`; the stage writes `records` of them.
struct RecordLayout {
  std::size_t record_bytes = 0;
  std::size_t counters = 0, sums = 0;
  std::size_t records = 0;
};

class TransferCheckpoint {
 public:
  // Opens (resume) or creates the checkpoint of `output`, whose records are appended
  // `chunk` at a time; throws brt::Error when resuming without a checkpoint, with different
  // settings, or starting afresh over an existing one.
  TransferCheckpoint(const std::string& output, const nlohmann::json& settings, bool resume,
                     const std::string& resume_command, std::size_t chunk);

  const std::string& folder() const { return folder_; }
  // Records of `stage` complete for object `object` (checked first when resuming).
  std::size_t done(const std::string& stage, std::size_t object, const RecordLayout& layout);
  // Appends the records of the next `count` items and counts them as complete; throws
  // brt::Error (naming the item) when one holds a non-finite value.
  void append(const std::string& stage, std::size_t object, const RecordLayout& layout,
              const std::vector<char>& records, std::size_t count);
  // Records [first, first + count) of a stage.
  std::vector<char> read(const std::string& stage, std::size_t object, const RecordLayout& layout, std::size_t first,
                         std::size_t count) const;
  // After the output is written: the checkpoint is no longer needed.
  void remove();

 private:
  struct Progress {
    std::size_t done = 0;
    std::vector<std::uint32_t> chunk_crcs;
    bool checked = false;  // resumed progress is checked against the file once
  };
  std::string records_path(const std::string& stage, std::size_t object) const;
  void check_resumed(const std::string& stage, std::size_t object, const RecordLayout& layout, Progress& p);
  void write_state() const;

  std::string folder_;
  std::size_t chunk_ = 1;
  std::map<std::string, Progress> progress_;  // "stage/object"
  int chunks_written_ = 0, interrupt_after_ = 0;
};

}  // namespace brt
