#pragma once
// Limits on what moire loads ("Confined file access"): a hostile or broken asset must
// not make moire allocate without bound. One process-wide set, fixed by the CLI before any work
// (`--max-image-size`, `--max-buffer-bytes`, `--max-asset-memory`, `--allow-external-uris`) and
// read by the loaders; tests change it through ScopedLoadLimits.
#include <cstdint>
#include <string>

namespace moire {

struct LoadLimits {
  // Largest width or height of a decoded image (textures, environment maps, compared images)
  // and of the rendered image. 16384 is lavapipe's maxImageDimension2D and the scene-file cap.
  uint32_t maxImageSize = 16384;
  // Largest single glTF buffer (the .bin or data URI), checked against buffers[i].byteLength
  // before anything is read. 1 GiB: far above any model moire ships or tests.
  uint64_t maxBufferBytes = uint64_t{1} << 30;
  // Everything one glTF brings in: its buffers, decoded images (RGBA8) and vertex data. 4 GiB.
  uint64_t maxAssetMemory = uint64_t{4} << 30;
  // glTF URIs may name files outside the asset's folder (still no schemes, no expansion).
  bool allowExternalUris = false;
};

// The process-wide limits (set once at start-up; not synchronised).
LoadLimits& loadLimits();

// Counts what one asset allocates against LoadLimits::maxAssetMemory; throws InputError naming
// `file`, `field` and the limit when a charge goes over it.
class AssetBudget {
 public:
  explicit AssetBudget(std::string file) : file_(std::move(file)) {}
  void charge(uint64_t bytes, const std::string& field, const std::string& what);
  uint64_t used() const { return used_; }

 private:
  std::string file_;
  uint64_t used_ = 0;
};

// Sets the limits for a scope (tests), restoring the previous ones on exit.
class ScopedLoadLimits {
 public:
  explicit ScopedLoadLimits(const LoadLimits& l) : saved_(loadLimits()) { loadLimits() = l; }
  ~ScopedLoadLimits() { loadLimits() = saved_; }
  ScopedLoadLimits(const ScopedLoadLimits&) = delete;
  ScopedLoadLimits& operator=(const ScopedLoadLimits&) = delete;

 private:
  LoadLimits saved_;
};

}  // namespace moire
