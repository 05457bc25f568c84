#include "core/caps.hpp"

#include <algorithm>

namespace moire {

std::vector<int> DeviceCaps::supportedSampleCounts() const {
  std::vector<int> out;
  for (int c : colorSampleCounts)
    if (std::find(depthSampleCounts.begin(), depthSampleCounts.end(), c) != depthSampleCounts.end())
      out.push_back(c);
  return out;
}

std::string joinInts(const std::vector<int>& v, const char* sep) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) {
    if (i) s += sep;
    s += std::to_string(v[i]);
  }
  return s;
}

}  // namespace moire
