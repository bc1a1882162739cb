#include "compressor/transfer/transfer_checkpoint.h"

#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/util/atomic_file.h"
#include "core/util/crc.h"
#include "core/util/error.h"
#include "core/util/interrupt.h"
#include "core/util/large_buffer.h"

namespace brt {
namespace {

// A record file starts with this header: what its records are, so that a file of another
// layout (an edited settings.json, a file copied from another run) is never read as this one.
struct FileHeader {
  char magic[8] = {'B', 'R', 'T', 'C', 'K', 'P', 'T', '1'};
  std::uint32_t version = 1;  // of this header and the record encoding
  std::uint32_t reserved = 0;
  std::uint64_t record_bytes = 0, counters = 0, sums = 0, records = 0;
};
static_assert(sizeof(FileHeader) == 48, "the header is written as it is laid out");

FileHeader header_for(const RecordLayout& l) {
  FileHeader h;
  h.record_bytes = l.record_bytes;
  h.counters = l.counters;
  h.sums = l.sums;
  h.records = l.records;
  return h;
}

// Why the header read from a file does not describe `layout`, or nothing when it does.
std::optional<std::string> header_mismatch(const FileHeader& read, const RecordLayout& layout) {
  const FileHeader want = header_for(layout);
  if (std::memcmp(read.magic, want.magic, sizeof want.magic) != 0) return std::string("not a checkpoint record file");
  if (read.version != want.version)
    return fmt::format("record encoding version {}, this build writes {}", read.version, want.version);
  if (read.record_bytes != want.record_bytes || read.counters != want.counters || read.sums != want.sums ||
      read.records != want.records)
    return fmt::format("records of {} bytes ({} counters, {} sums), {} of them; this run writes {} bytes ({}, {}), {}",
                       read.record_bytes, read.counters, read.sums, read.records, want.record_bytes, want.counters,
                       want.sums, want.records);
  return std::nullopt;
}

// The first record holding a non-finite sum or float, if any.
std::optional<std::size_t> first_non_finite(const RecordLayout& l, const char* records, std::size_t count) {
  const std::size_t floats_from = 8 * (l.counters + l.sums);
  for (std::size_t r = 0; r < count; ++r) {
    const char* record = records + r * l.record_bytes;
    for (std::size_t s = 0; s < l.sums; ++s) {
      double v;
      std::memcpy(&v, record + 8 * (l.counters + s), 8);
      if (!std::isfinite(v)) return r;
    }
    for (std::size_t at = floats_from; at + 4 <= l.record_bytes; at += 4) {
      float v;
      std::memcpy(&v, record + at, 4);
      if (!std::isfinite(v)) return r;
    }
  }
  return std::nullopt;
}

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

void warn(const std::string& message) { fmt::print(stderr, "brt-compress: warning: {}\n", message); }

}  // namespace

TransferCheckpoint::TransferCheckpoint(const std::string& output, const nlohmann::json& settings, bool resume,
                                       const std::string& resume_command, std::size_t chunk)
    : folder_(output + ".checkpoint"),
      chunk_(std::max<std::size_t>(1, chunk)),
      interrupt_after_(interrupt_after_from_environment()) {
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
    // A state.json that cannot be read loses nothing but time: every stage is checked
    // against its file anyway, so its progress is recomputed.
    nlohmann::json state;
    try {
      state = read_json(state_path);
    } catch (const Error& e) {
      warn(std::string(e.what()) + ": computing every stage again");
    }
    if (!state.is_object()) state = nlohmann::json::object();
    for (const auto& [key, value] : state.items()) {
      Progress p;
      const auto done = value.find("done");
      const auto crcs = value.find("chunks");
      if (!value.is_object() || done == value.end() || !done->is_number_unsigned() || crcs == value.end() ||
          !crcs->is_array()) {
        warn(fmt::format("{}: '{}' is not a stage's progress: computing it again", state_path, key));
        continue;
      }
      p.done = done->get<std::size_t>();
      for (const auto& c : *crcs)
        if (c.is_number_unsigned()) p.chunk_crcs.push_back(c.get<std::uint32_t>());
      progress_[key] = p;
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

std::string TransferCheckpoint::records_path(const std::string& stage, std::size_t object) const {
  return fmt::format("{}/{}-{}.bin", folder_, stage, object);
}

// Keeps the resumed progress of a stage only as far as its file holds it intact.
void TransferCheckpoint::check_resumed(const std::string& stage, std::size_t object, const RecordLayout& layout,
                                       Progress& p) {
  p.checked = true;
  const std::string path = records_path(stage, object);
  const std::size_t claimed = std::min(p.done, layout.records);
  std::size_t intact = 0;  // complete chunks that pass every check
  std::string why;
  std::ifstream in(path, std::ios::binary);
  FileHeader header;
  if (claimed == 0) {
    why = "";
  } else if (!in || !in.read(reinterpret_cast<char*>(&header), sizeof header)) {
    why = "missing or shorter than its header";
  } else if (const auto mismatch = header_mismatch(header, layout)) {
    why = *mismatch;
  } else {
    std::vector<char> chunk;
    const std::size_t chunks = (claimed + chunk_ - 1) / chunk_;
    for (std::size_t k = 0; k < chunks && why.empty(); ++k) {
      const std::size_t count = std::min(chunk_, claimed - k * chunk_);
      chunk.resize(count * layout.record_bytes);
      if (!in.read(chunk.data(), static_cast<std::streamsize>(chunk.size())))
        why = fmt::format("records {}..{} are cut off", k * chunk_, k * chunk_ + count - 1);
      else if (k >= p.chunk_crcs.size() || bytes_crc32(chunk.data(), chunk.size()) != p.chunk_crcs[k])
        why = fmt::format("records {}..{} do not match their checksum", k * chunk_, k * chunk_ + count - 1);
      else if (const auto bad = first_non_finite(layout, chunk.data(), count))
        why = fmt::format("record {} holds a non-finite value", k * chunk_ + *bad);
      else
        ++intact;
    }
  }
  const std::size_t kept = std::min(claimed, intact * chunk_);
  if (kept == p.done && why.empty()) return;
  if (!why.empty())
    warn(fmt::format("{}: {}: computing it again from record {} of {}", path, why, kept, layout.records));
  p.done = kept;
  p.chunk_crcs.resize(kept == 0 ? 0 : (kept + chunk_ - 1) / chunk_);
  write_state();
}

std::size_t TransferCheckpoint::done(const std::string& stage, std::size_t object, const RecordLayout& layout) {
  const auto it = progress_.find(fmt::format("{}/{}", stage, object));
  if (it == progress_.end()) return 0;
  if (!it->second.checked) check_resumed(stage, object, layout, it->second);
  return it->second.done;
}

void TransferCheckpoint::write_state() const {
  nlohmann::json state = nlohmann::json::object();
  for (const auto& [key, p] : progress_) state[key] = {{"done", p.done}, {"chunks", p.chunk_crcs}};
  DeferInterrupts hold;  // the count and the records it counts agree whenever we stop
  write_json(folder_ + "/state.json", state);
}

void TransferCheckpoint::append(const std::string& stage, std::size_t object, const RecordLayout& layout,
                                const std::vector<char>& records, std::size_t count) {
  if (const auto bad = first_non_finite(layout, records.data(), count))
    throw Error(fmt::format("{} stage of object {}: record {} holds a non-finite value; nothing of it is kept", stage,
                            object, done(stage, object, layout) + *bad));
  const std::string path = records_path(stage, object);
  const std::size_t first = done(stage, object, layout);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT, 0644);
  if (fd < 0) throw Error(fmt::format("{}: cannot open the checkpoint file: {}", path, std::strerror(errno)));
  const FileHeader header = header_for(layout);
  const off_t offset = static_cast<off_t>(sizeof header + first * layout.record_bytes);
  // A killed run may have written part of a chunk it never counted: cut it off.
  bool ok = ::ftruncate(fd, offset) == 0;
  auto write_all = [&](const char* data, std::size_t size, off_t at) {
    for (std::size_t written = 0; ok && written < size;) {
      const ssize_t n = ::pwrite(fd, data + written, size - written, at + static_cast<off_t>(written));
      ok = n > 0;
      written += ok ? static_cast<std::size_t>(n) : 0;
    }
  };
  if (first == 0) write_all(reinterpret_cast<const char*>(&header), sizeof header, 0);
  write_all(records.data(), records.size(), offset);
  ok = ok && ::fdatasync(fd) == 0;
  // The records are on disk: their page-cache pages go back to the kernel at once, so the
  // next chunk's are pages it has just used instead of fresh ones (the stages write 8 GB at
  // level 2; on the virtual machine this was measured on a fresh page-cache gigabyte cost
  // 1.2 to 1.5 s of kernel time). Measured at level 2 (two pairs, with and without): the
  // lobe sample 3.85 -> 2.39 s when it starts on fresh memory (2.32 -> 2.41 when the run
  // before has just freed its pages), the bounces 30.5 -> 28.9 and 30.5 -> 29.1 s, and the
  // compression, which then reads the records from disk, 48.2 -> 50.3 and 48.5 -> 50.6 s.
  if (ok) ::posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED);
  const int error = errno;
  ::close(fd);
  if (!ok) throw Error(fmt::format("{}: writing the checkpoint failed: {}", path, std::strerror(error)));
  Progress& p = progress_[fmt::format("{}/{}", stage, object)];
  p.checked = true;
  p.done = first + count;
  p.chunk_crcs.push_back(bytes_crc32(records.data(), records.size()));
  write_state();
  if (interrupt_after_ > 0 && ++chunks_written_ == interrupt_after_) std::raise(SIGINT);
}

std::vector<char> TransferCheckpoint::read(const std::string& stage, std::size_t object, const RecordLayout& layout,
                                           std::size_t first, std::size_t count) const {
  const std::string path = records_path(stage, object);
  std::vector<char> out = large_buffer(count * layout.record_bytes);
  const off_t at = static_cast<off_t>(sizeof(FileHeader) + first * layout.record_bytes);
  std::size_t got = 0;
  const int fd = ::open(path.c_str(), O_RDONLY);
  while (fd >= 0 && got < out.size()) {
    const ssize_t n = ::pread(fd, out.data() + got, out.size() - got, at + static_cast<off_t>(got));
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  if (fd >= 0) {
    // As after an append: the pages the records came through go back at once, for the next
    // chunk's read to reuse. Measured at level 2 (two pairs, with and without): kernel time
    // 19.6 -> 13.8 and 18.3 -> 14.1 s, the bounces 29.8 -> 28.6 and 29.9 -> 29.2 s.
    ::posix_fadvise(fd, at, static_cast<off_t>(out.size()), POSIX_FADV_DONTNEED);
    ::close(fd);
  }
  if (got != out.size())
    throw Error(
        fmt::format("{}: the checkpoint lost records {}..{} of {} bytes while the run was reading it; run again "
                    "with --resume to compute them again",
                    path, first, first + count - 1, layout.record_bytes));
  return out;
}

void TransferCheckpoint::remove() {
  set_interrupt_note("");
  std::error_code ec;
  std::filesystem::remove_all(folder_, ec);
}

}  // namespace brt
