#pragma once
// Outputs appear whole or not at all: everything is written to a temporary file in the
// destination's folder and renamed over the destination only once it is complete.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace brt {

// A temporary path next to `destination`, keeping its extension (image writers choose the
// format by extension). The file is removed on destruction unless commit() succeeded, and
// by the interrupt handler (core/util/interrupt.h) if the program is stopped first.
class TemporaryOutput {
 public:
  explicit TemporaryOutput(std::string destination);
  ~TemporaryOutput();
  TemporaryOutput(const TemporaryOutput&) = delete;
  TemporaryOutput& operator=(const TemporaryOutput&) = delete;

  const std::string& path() const { return temporary_; }
  // Renames the temporary file onto the destination; throws brt::Error on failure.
  void commit();

 private:
  std::string destination_;
  std::string temporary_;
  bool committed_ = false;
  int interrupt_slot_ = -1;
};

// Outputs that belong together (an image and its sidecar): each is written to its
// temporary path, and commit() renames them all with interrupts held back, so they appear
// together or not at all.
class OutputGroup {
 public:
  // The temporary path to write `destination` to.
  const std::string& add(const std::string& destination);
  void commit();

 private:
  std::vector<std::unique_ptr<TemporaryOutput>> outputs_;
};

// Checked before any work: every output's folder exists and is writable, no output is an
// existing folder, one of the inputs or inside an input folder, and no two outputs are the
// same file (paths compared after resolving the folders, links and "..": a.json and
// ./x/../a.json are the same). Throws brt::Error naming both paths.
void check_output_paths(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs);

// Throws brt::Error naming `path` and `option` unless the path ends in `extension` (".brt").
void check_output_extension(const std::string& path, const std::string& extension, const std::string& option);

void write_file_atomically(const std::string& destination, const std::vector<std::uint8_t>& bytes);

// Throws brt::Error naming `path` unless it is an existing regular file: a folder, a device
// (/dev/zero never ends) or a pipe is refused before anything is read.
void check_input_file(const std::string& path);

// The whole file, bounded by its size; throws brt::Error naming the file when it cannot be
// read.
std::vector<std::uint8_t> read_whole_file(const std::string& path);

}  // namespace brt
