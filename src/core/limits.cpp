#include "core/limits.hpp"

#include "core/error.hpp"

namespace moire {

LoadLimits& loadLimits() {
  static LoadLimits limits;
  return limits;
}

void AssetBudget::charge(uint64_t bytes, const std::string& field, const std::string& what) {
  const uint64_t limit = loadLimits().maxAssetMemory;
  if (bytes > limit || used_ > limit - bytes)
    throw InputError(file_, field,
                     what + " (" + std::to_string(bytes) + " bytes) brings the asset to " +
                         std::to_string(used_ + (bytes > limit ? 0 : bytes)) +
                         (bytes > limit ? "+" : "") + " bytes, over --max-asset-memory " +
                         std::to_string(limit));
  used_ += bytes;
}

}  // namespace moire
