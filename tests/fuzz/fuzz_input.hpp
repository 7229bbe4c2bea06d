#pragma once
// What the fuzz targets share: the parsers under test read files, so each input is written to
// a file of this process's own scratch directory first.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace situated::fuzz {

// Writes bytes to <scratch>/<name> and returns that path. The scratch directory is made once
// per process under $TMPDIR (or /tmp) and removed when the process exits normally.
std::string write_input(const std::string& name, std::span<const uint8_t> bytes);

// The path <scratch>/<name> without writing it (for a second file next to the input).
std::string scratch_path(const std::string& name);

// The next [u16 length, little-endian][bytes] chunk of `bytes` from `off` (moved past it), the
// length cut to what is left; empty once fewer than 2 bytes are left.
std::span<const uint8_t> take_chunk(std::span<const uint8_t> bytes, size_t& off);

// A record file (common/store) whose CRCs are right, so the fuzzer reaches the payload parser:
// the input is read as [u16 length][payload] pairs, little-endian, the last one cut short.
std::string as_record_file(std::span<const uint8_t> bytes);

}  // namespace situated::fuzz
