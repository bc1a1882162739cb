#include "core/util/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/util/error.h"
#include "core/util/interrupt.h"

namespace brt {

TemporaryOutput::TemporaryOutput(std::string destination) : destination_(std::move(destination)) {
  const std::filesystem::path target(destination_);
  const std::string name =
      "." + target.stem().string() + ".tmp" + std::to_string(::getpid()) + target.extension().string();
  temporary_ = (target.parent_path() / name).string();
  interrupt_slot_ = register_temporary(temporary_, false);
}

TemporaryOutput::~TemporaryOutput() {
  if (!committed_) std::remove(temporary_.c_str());
  unregister_temporary(interrupt_slot_);
}

void TemporaryOutput::commit() {
  if (std::rename(temporary_.c_str(), destination_.c_str()) != 0)
    throw Error(destination_ + ": cannot write: " + std::strerror(errno));
  committed_ = true;
  unregister_temporary(interrupt_slot_);
  interrupt_slot_ = -1;
}

const std::string& OutputGroup::add(const std::string& destination) {
  outputs_.push_back(std::make_unique<TemporaryOutput>(destination));
  return outputs_.back()->path();
}

void OutputGroup::commit() {
  const DeferInterrupts deferred;
  for (const auto& output : outputs_) output->commit();
}

namespace {

// The path with its folder resolved (links, "..", relative parts); the name kept as is.
std::filesystem::path resolved(const std::string& path) {
  const std::filesystem::path p = std::filesystem::absolute(path);
  std::error_code ec;
  const std::filesystem::path folder = std::filesystem::weakly_canonical(p.parent_path(), ec);
  return (ec ? p.parent_path() : folder) / p.filename();
}

// The destination's folder exists and is writable: checked before long work, so that a
// fit is not lost to a typo in the output path.
void check_writable_destination(const std::string& destination) {
  std::filesystem::path folder = std::filesystem::path(destination).parent_path();
  if (folder.empty()) folder = ".";
  if (!std::filesystem::is_directory(folder))
    throw Error(destination + ": cannot write: folder " + folder.string() + " does not exist");
  if (::access(folder.c_str(), W_OK) != 0)
    throw Error(destination + ": cannot write: folder " + folder.string() + " is not writable");
}

bool inside(const std::filesystem::path& path, const std::filesystem::path& folder) {
  auto f = folder.begin(), p = path.begin();
  for (; f != folder.end(); ++f, ++p)
    if (p == path.end() || *p != *f) return false;
  return p != path.end();
}

}  // namespace

void check_output_paths(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    if (std::filesystem::is_directory(outputs[i]))
      throw Error(outputs[i] + ": is a folder; expected the name of a file to write");
    check_writable_destination(outputs[i]);
    const std::filesystem::path out = resolved(outputs[i]);
    for (const std::string& input : inputs) {
      const std::filesystem::path in = resolved(input);
      if (out == in) throw Error(outputs[i] + ": is also an input (" + input + "); refusing to overwrite it");
      if (std::filesystem::is_directory(input) && inside(out, in))
        throw Error(outputs[i] + ": lies inside the input folder " + input + "; refusing to write there");
    }
    for (std::size_t j = 0; j < i; ++j)
      if (out == resolved(outputs[j])) throw Error(outputs[i] + ": is the same file as the output " + outputs[j]);
  }
}

void check_output_extension(const std::string& path, const std::string& extension, const std::string& option) {
  if (std::filesystem::path(path).extension() != extension)
    throw Error(path + ": " + option + " must end in " + extension);
}

void write_file_atomically(const std::string& destination, const std::vector<std::uint8_t>& bytes) {
  TemporaryOutput output(destination);
  {
    std::ofstream file(output.path(), std::ios::binary | std::ios::trunc);
    if (!file) throw Error(destination + ": cannot create file: " + std::strerror(errno));
    file.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    file.flush();
    if (!file) throw Error(destination + ": write failed: " + std::strerror(errno));
  }
  output.commit();
}

void check_input_file(const std::string& path) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw Error(path + ": no such file");
  if (std::filesystem::is_directory(status)) throw Error(path + ": is a folder, expected a file");
  if (!std::filesystem::is_regular_file(status)) throw Error(path + ": is not a regular file (a device or a pipe?)");
}

std::vector<std::uint8_t> read_whole_file(const std::string& path) {
  check_input_file(path);
  std::ifstream file(path, std::ios::binary);
  if (!file) throw Error(path + ": cannot open: " + std::strerror(errno));
  const std::uintmax_t size = std::filesystem::file_size(path);
  std::vector<std::uint8_t> bytes(size);
  file.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size));
  if (static_cast<std::uintmax_t>(file.gcount()) != size) throw Error(path + ": read failed");
  return bytes;
}

}  // namespace brt
