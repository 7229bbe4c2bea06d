#include "situated/store/record_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace situated::store {

namespace {
constexpr char kMagic[8] = {'S', 'I', 'T', 'R', 'E', 'C', '1', '\n'};
constexpr size_t kHeaderBytes = 8;  // length + CRC
// Larger records are certainly a corrupt length field (a sample is ~100 bytes, a model ~1 kB).
constexpr uint32_t kMaxRecordBytes = 64u << 20;

uint32_t get_u32(const unsigned char* b) {
  return static_cast<uint32_t>(b[0]) | static_cast<uint32_t>(b[1]) << 8 | static_cast<uint32_t>(b[2]) << 16 |
         static_cast<uint32_t>(b[3]) << 24;
}
void put_u32(unsigned char* b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[i] = static_cast<unsigned char>(v >> (8 * i));
}
std::string sys_error(const std::string& what, const std::string& path) {
  return path + ": " + what + ": " + std::strerror(errno);
}
void write_all(int fd, const void* data, size_t n, const std::string& path) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw StoreError(sys_error("write failed", path));
    }
    p += w;
    n -= static_cast<size_t>(w);
  }
}
std::string frame(const std::string& payload) {
  unsigned char h[kHeaderBytes];
  put_u32(h, static_cast<uint32_t>(payload.size()));
  put_u32(h + 4, crc32(payload));
  std::string out(reinterpret_cast<const char*>(h), kHeaderBytes);
  out += payload;
  return out;
}
}  // namespace

uint32_t crc32(const std::string& bytes) {
  uLong c = ::crc32(0L, Z_NULL, 0);
  c = ::crc32(c, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size()));
  return static_cast<uint32_t>(c);
}

ReadResult read_records(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw StoreError(path + ": cannot open (" + std::strerror(errno) + ")");
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (data.size() < sizeof kMagic || std::memcmp(data.data(), kMagic, sizeof kMagic) != 0)
    throw StoreError(path + ": not a situated record file (bad magic at offset 0)");
  ReadResult r;
  size_t off = sizeof kMagic;
  r.valid_bytes = off;
  const auto* b = reinterpret_cast<const unsigned char*>(data.data());
  while (off < data.size()) {
    if (data.size() - off < kHeaderBytes) {
      r.torn = "file ends inside the header of a record at offset " + std::to_string(off);
      break;
    }
    const uint32_t len = get_u32(b + off);
    const uint32_t crc = get_u32(b + off + 4);
    if (len > kMaxRecordBytes)
      throw StoreError(path + ": corrupt record length " + std::to_string(len) + " at offset " + std::to_string(off));
    if (data.size() - off - kHeaderBytes < len) {
      r.torn = "file ends inside a record of " + std::to_string(len) + " bytes at offset " + std::to_string(off);
      break;
    }
    std::string payload = data.substr(off + kHeaderBytes, len);
    if (crc32(payload) != crc) {
      // A bad CRC on the very last record is a torn write; anywhere else it is corruption.
      if (off + kHeaderBytes + len == data.size()) {
        r.torn = "the last record (offset " + std::to_string(off) + ") fails its CRC";
        break;
      }
      throw StoreError(path + ": corrupt record (CRC mismatch) at offset " + std::to_string(off));
    }
    r.records.push_back(std::move(payload));
    off += kHeaderBytes + len;
    r.valid_bytes = off;
  }
  return r;
}

RecordWriter::RecordWriter(const std::string& path) : path_(path) {
  namespace fs = std::filesystem;
  if (fs::exists(path)) {
    const ReadResult r = read_records(path);  // throws on corruption: nothing is touched
    records_ = r.records.size();
    if (r.torn) {
      // Keep the torn bytes aside for inspection, then cut the file back to whole records.
      const std::string aside = path + ".torn-" + std::to_string(r.valid_bytes);
      {
        std::ifstream in(path, std::ios::binary);
        in.seekg(static_cast<std::streamoff>(r.valid_bytes));
        std::ofstream outf(aside, std::ios::binary);
        outf << in.rdbuf();
      }
      if (::truncate(path.c_str(), static_cast<off_t>(r.valid_bytes)) != 0)
        throw StoreError(sys_error("cannot cut back the torn tail", path));
      torn_note_ = path + ": " + *r.torn + "; kept " + std::to_string(records_) + " whole records, moved the torn bytes to " + aside;
    }
  }
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw StoreError(sys_error("cannot open for appending", path));
  struct stat st {};
  if (::fstat(fd_, &st) != 0) throw StoreError(sys_error("cannot stat", path));
  size_ = static_cast<uint64_t>(st.st_size);
  if (size_ == 0) {
    write_all(fd_, kMagic, sizeof kMagic, path_);
    if (::fsync(fd_) != 0) throw StoreError(sys_error("fsync failed", path_));
    size_ = sizeof kMagic;
  }
}

RecordWriter::~RecordWriter() {
  if (fd_ >= 0) ::close(fd_);
}

void RecordWriter::append(const std::string& payload) {
  if (payload.size() > kMaxRecordBytes) throw StoreError(path_ + ": record too large");
  if (broken_) throw StoreError(path_ + ": an earlier failed write could not be undone; reopen the file");
  const std::string rec = frame(payload);
  try {
    write_all(fd_, rec.data(), rec.size(), path_);
    if (::fsync(fd_) != 0) throw StoreError(sys_error("fsync failed", path_));
  } catch (const StoreError&) {
    // A full disk may have taken part of the record: cut it off, so that the next append
    // follows the last whole record and the file stays readable.
    const int saved = errno;
    if (::ftruncate(fd_, static_cast<off_t>(size_)) != 0) broken_ = true;
    errno = saved;
    throw;
  }
  size_ += rec.size();
  ++records_;
}

void write_single(const std::string& path, const std::string& payload) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw StoreError(sys_error("cannot create", tmp));
  try {
    write_all(fd, kMagic, sizeof kMagic, tmp);
    const std::string rec = frame(payload);
    write_all(fd, rec.data(), rec.size(), tmp);
    if (::fsync(fd) != 0) throw StoreError(sys_error("fsync failed", tmp));
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw StoreError(sys_error("cannot rename onto", path));
}

std::string read_single(const std::string& path) {
  const ReadResult r = read_records(path);
  if (r.torn) throw StoreError(path + ": truncated: " + *r.torn);
  if (r.records.size() != 1)
    throw StoreError(path + ": expected one record, found " + std::to_string(r.records.size()));
  return r.records.front();
}

}  // namespace situated::store
