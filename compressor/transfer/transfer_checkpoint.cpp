#include "compressor/transfer/transfer_checkpoint.h"

#include <fcntl.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "core/asset/atomic_file.h"
#include "core/util/error.h"
#include "core/util/interrupt.h"

namespace brt {
namespace {

nlohmann::json read_json(const std::string& path) {
  const std::vector<std::uint8_t> bytes = read_whole_file(path);
  try {
    return nlohmann::json::parse(bytes.begin(), bytes.end());
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: not a valid checkpoint file ({}); remove the folder to start afresh", path, e.what()));
  }
}

void write_json(const std::string& path, const nlohmann::json& value) {
  const std::string text = value.dump(1);
  write_file_atomically(path, std::vector<std::uint8_t>(text.begin(), text.end()));
}

// The settings that differ, as "key (checkpoint A, now B)".
std::string differences(const nlohmann::json& stored, const nlohmann::json& now) {
  std::string out;
  for (auto it = now.begin(); it != now.end(); ++it) {
    const auto was = stored.find(it.key());
    if (was != stored.end() && *was == it.value()) continue;
    out += fmt::format("{}{} (checkpoint {}, now {})", out.empty() ? "" : "; ", it.key(),
                       was == stored.end() ? "absent" : was->dump(), it.value().dump());
  }
  return out;
}

// Tests interrupt a run at chosen points: BRT_TEST_INTERRUPT_AFTER_CHUNKS=N raises SIGINT
// once N chunks have been checkpointed, exactly as a user's Ctrl-C would arrive.
int interrupt_after_from_environment() {
  const char* value = std::getenv("BRT_TEST_INTERRUPT_AFTER_CHUNKS");
  return value ? std::atoi(value) : 0;
}

}  // namespace

TransferCheckpoint::TransferCheckpoint(const std::string& output, const nlohmann::json& settings, bool resume,
                                       const std::string& resume_command)
    : folder_(output + ".checkpoint"), interrupt_after_(interrupt_after_from_environment()) {
  const std::string settings_path = folder_ + "/settings.json", state_path = folder_ + "/state.json";
  const bool exists = std::filesystem::exists(settings_path);
  if (resume && !exists)
    throw Error(fmt::format("--resume: no checkpoint {} (it is removed when a run completes)", folder_));
  if (!resume && std::filesystem::exists(folder_))
    throw Error(
        fmt::format("{}: a checkpoint of an interrupted run is there: add --resume to continue it, or remove "
                    "the folder to start afresh",
                    folder_));
  if (resume) {
    const std::string diff = differences(read_json(settings_path), settings);
    if (!diff.empty())
      throw Error(
          fmt::format("--resume: {} was made with other inputs or settings: {}; remove the folder to start "
                      "afresh",
                      folder_, diff));
    const nlohmann::json state = read_json(state_path);
    for (const auto& [key, value] : state.items()) {
      if (!value.is_number_unsigned())
        throw Error(fmt::format("{}: '{}' is not a vertex count; remove the folder to start afresh", state_path, key));
      done_[key] = value.get<std::size_t>();
    }
  } else {
    std::error_code ec;
    std::filesystem::create_directory(folder_, ec);
    if (ec) throw Error(fmt::format("{}: cannot create the checkpoint folder: {}", folder_, ec.message()));
    write_json(settings_path, settings);
    write_state();
  }
  set_interrupt_note(fmt::format("the checkpoint {} is kept: continue with\n  {} --resume", folder_, resume_command));
}

std::size_t TransferCheckpoint::done(const std::string& stage, std::size_t object) const {
  const auto it = done_.find(fmt::format("{}/{}", stage, object));
  return it == done_.end() ? 0 : it->second;
}

std::string TransferCheckpoint::records_path(const std::string& stage, std::size_t object) const {
  return fmt::format("{}/{}-{}.bin", folder_, stage, object);
}

void TransferCheckpoint::write_state() const {
  nlohmann::json state = nlohmann::json::object();
  for (const auto& [key, value] : done_) state[key] = value;
  DeferInterrupts hold;  // the count and the records it counts agree whenever we stop
  write_json(folder_ + "/state.json", state);
}

void TransferCheckpoint::append(const std::string& stage, std::size_t object, const std::vector<char>& records,
                                std::size_t vertices) {
  const std::string path = records_path(stage, object);
  const std::size_t first = done(stage, object), record_bytes = vertices > 0 ? records.size() / vertices : 0;
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT, 0644);
  if (fd < 0) throw Error(fmt::format("{}: cannot open the checkpoint file: {}", path, std::strerror(errno)));
  const off_t offset = static_cast<off_t>(first * record_bytes);
  // A killed run may have written part of a chunk it never counted: cut it off.
  bool ok = ::ftruncate(fd, offset) == 0;
  for (std::size_t at = 0; ok && at < records.size();) {
    const ssize_t n = ::pwrite(fd, records.data() + at, records.size() - at, offset + static_cast<off_t>(at));
    ok = n > 0;
    at += ok ? static_cast<std::size_t>(n) : 0;
  }
  ok = ok && ::fdatasync(fd) == 0;
  const int error = errno;
  ::close(fd);
  if (!ok) throw Error(fmt::format("{}: writing the checkpoint failed: {}", path, std::strerror(error)));
  done_[fmt::format("{}/{}", stage, object)] = first + vertices;
  write_state();
  if (interrupt_after_ > 0 && ++chunks_written_ == interrupt_after_) std::raise(SIGINT);
}

std::vector<char> TransferCheckpoint::read(const std::string& stage, std::size_t object, std::size_t first,
                                           std::size_t count, std::size_t record_bytes) const {
  const std::string path = records_path(stage, object);
  std::ifstream in(path, std::ios::binary);
  std::vector<char> out(count * record_bytes);
  in.seekg(static_cast<std::streamoff>(first * record_bytes));
  in.read(out.data(), static_cast<std::streamsize>(out.size()));
  if (!in || static_cast<std::size_t>(in.gcount()) != out.size())
    throw Error(
        fmt::format("{}: the checkpoint is shorter than state.json says (records {}..{} of {} bytes); remove "
                    "the folder to start afresh",
                    path, first, first + count, record_bytes));
  return out;
}

void TransferCheckpoint::remove() {
  set_interrupt_note("");
  std::error_code ec;
  std::filesystem::remove_all(folder_, ec);
}

}  // namespace brt
