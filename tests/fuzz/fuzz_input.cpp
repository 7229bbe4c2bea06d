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

std::string as_record_file(std::span<const uint8_t> bytes) {
  const std::string path = scratch_path("records.rec");
  fs::remove(path);
  store::RecordWriter writer(path);
  size_t off = 0;
  while (off < bytes.size()) {
    size_t n = bytes[off];
    if (off + 1 < bytes.size()) n |= static_cast<size_t>(bytes[off + 1]) << 8;
    off += 2;
    n = std::min(n, bytes.size() - std::min(off, bytes.size()));
    writer.append(std::string(reinterpret_cast<const char*>(bytes.data()) + off, n));
    off += n;
  }
  return path;
}

}  // namespace situated::fuzz
