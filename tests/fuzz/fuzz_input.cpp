#include "fuzz_input.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "situated/store/record_file.hpp"

namespace fs = std::filesystem;

namespace situated::fuzz {
namespace {

// The scratch directory: tmpfs when there is one, so the record files' fsyncs cost nothing.
class Scratch {
 public:
  Scratch() {
    const char* tmp = std::getenv("TMPDIR");
    const fs::path base = tmp != nullptr ? fs::path(tmp) : fs::exists("/dev/shm") ? fs::path("/dev/shm") : fs::path("/tmp");
    dir_ = base / ("situated-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
};

const fs::path& scratch_dir() {
  static const Scratch scratch;  // one per process: the harness's only state
  return scratch.dir();
}

}  // namespace

std::string scratch_path(const std::string& name) { return (scratch_dir() / name).string(); }

std::string write_input(const std::string& name, std::span<const uint8_t> bytes) {
  const std::string path = scratch_path(name);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error(path + ": cannot write the fuzz input");
  return path;
}

std::span<const uint8_t> take_chunk(std::span<const uint8_t> bytes, size_t& off) {
  if (off + 2 > bytes.size()) {
    off = bytes.size();
    return {};
  }
  const size_t n = std::min<size_t>(bytes[off] | static_cast<size_t>(bytes[off + 1]) << 8, bytes.size() - off - 2);
  const std::span<const uint8_t> chunk = bytes.subspan(off + 2, n);
  off += 2 + n;
  return chunk;
}

std::string as_record_file(std::span<const uint8_t> bytes) {
  const std::string path = scratch_path("records.rec");
  fs::remove(path);
  store::RecordWriter writer(path);
  for (size_t off = 0; off < bytes.size();) {
    const std::span<const uint8_t> chunk = take_chunk(bytes, off);
    writer.append(std::string(reinterpret_cast<const char*>(chunk.data()), chunk.size()));
  }
  return path;
}

}  // namespace situated::fuzz
