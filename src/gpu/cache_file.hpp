#pragma once
// What moire's own disk caches share (the mip chains, the frozen shader modules): a checksum and
// the one way a cache file is written.
#include <cstddef>
#include <cstdint>
#include <string>

namespace moire::gpu {

// FNV-1a, 64-bit (Fowler, Noll, Vo: offset basis 14695981039346656037, prime 1099511628211),
// over `n` bytes, continuing from `h`.
uint64_t fnv1a(const void* data, size_t n, uint64_t h = 14695981039346656037ull);

// `head` then `body` into `file` (its folder made when missing), through a temporary file and a
// rename, so a concurrent reader sees the old file or the new one, never half of one. False when
// anything fails (nothing is left behind); a cache that cannot be written costs time only.
bool writeCacheFile(const std::string& file, const void* head, size_t headBytes, const void* body,
                    size_t bodyBytes);

}  // namespace moire::gpu
