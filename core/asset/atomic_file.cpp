#include "core/asset/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/util/error.h"

namespace brt {

TemporaryOutput::TemporaryOutput(std::string destination) : destination_(std::move(destination)) {
  const std::filesystem::path target(destination_);
  const std::string name =
      "." + target.stem().string() + ".tmp" + std::to_string(::getpid()) + target.extension().string();
  temporary_ = (target.parent_path() / name).string();
}

TemporaryOutput::~TemporaryOutput() {
  if (!committed_) std::remove(temporary_.c_str());
}

void TemporaryOutput::commit() {
  if (std::rename(temporary_.c_str(), destination_.c_str()) != 0)
    throw Error(destination_ + ": cannot write: " + std::strerror(errno));
  committed_ = true;
}

void check_writable_destination(const std::string& destination) {
  std::filesystem::path folder = std::filesystem::path(destination).parent_path();
  if (folder.empty()) folder = ".";
  if (!std::filesystem::is_directory(folder))
    throw Error(destination + ": cannot write: folder " + folder.string() + " does not exist");
  if (::access(folder.c_str(), W_OK) != 0)
    throw Error(destination + ": cannot write: folder " + folder.string() + " is not writable");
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

std::vector<std::uint8_t> read_whole_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw Error(path + ": cannot open: " + std::strerror(errno));
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (file.bad()) throw Error(path + ": read failed");
  return bytes;
}

}  // namespace brt
