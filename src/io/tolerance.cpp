#include "io/tolerance.hpp"

#include <sstream>

namespace moire {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

}  // namespace

std::vector<std::string> toleranceFailures(const Tolerance& t, const CompareMetrics& m,
                                           const std::optional<FlipStats>& flip) {
  std::vector<std::string> out;
  // failCount counts pixels beyond maxAbs, as `moire compare` does.
  if (m.failPercent > t.maxFailPercent)
    out.push_back(num(m.failPercent) + " % of pixels differ by more than " + num(t.maxAbs) +
                  " (allowed " + num(t.maxFailPercent) + " %)");
  if (t.hardMaxAbs && m.maxAbs > *t.hardMaxAbs)
    out.push_back("max abs " + num(m.maxAbs) + " at (" + std::to_string(m.worstX) + ", " +
                  std::to_string(m.worstY) + ") is over " + num(*t.hardMaxAbs));
  if (t.minPsnr && m.psnr < *t.minPsnr)
    out.push_back("PSNR " + num(m.psnr) + " dB is under " + num(*t.minPsnr) + " dB");
  if (t.maxFlip && flip && flip->mean > *t.maxFlip)
    out.push_back("mean FLIP " + num(flip->mean) + " is over " + num(*t.maxFlip));
  return out;
}

std::string describeTolerance(const Tolerance& t) {
  if (t.exact()) return "exact (no pixel may differ)";
  std::string s =
      "max abs " + num(t.maxAbs) + " on all but " + num(t.maxFailPercent) + " % of pixels";
  if (t.hardMaxAbs) s += ", none over " + num(*t.hardMaxAbs);
  if (t.minPsnr) s += ", PSNR >= " + num(*t.minPsnr) + " dB";
  if (t.maxFlip) s += ", mean FLIP <= " + num(*t.maxFlip);
  return s;
}

}  // namespace moire
