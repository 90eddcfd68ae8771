#pragma once
// A chunk's compression as MCAP names it: "" (none), "zstd" (a zstd frame), "lz4" (an LZ4 frame).

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace swarm::recording {

enum class Compression { none, zstd, lz4 };

// The MCAP name of a compression, and back (nullopt: not one this build reads).
std::string_view compression_name(Compression c);
std::optional<Compression> compression_from_name(std::string_view name);

// Compresses `in` (zstd at level 1 and lz4's default: a recorder's CPU matters more than the last
// few percent of size, docs/results/2026-12-25-mcap-recordings.md).
std::string compress(Compression c, std::string_view in);
// The largest chunk a reader decompresses (ours are 1 MiB; other writers' a few MiB).
inline constexpr std::uint64_t kMaxChunkBytes = 1ull << 30;

// Decompresses to exactly `size` bytes; throws std::runtime_error when the data is not a valid
// frame of that size, or `size` is above kMaxChunkBytes.
std::string decompress(Compression c, std::span<const std::uint8_t> in, std::uint64_t size);

}  // namespace swarm::recording
