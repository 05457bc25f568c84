#pragma once
// `moire check`'s HTML report: one self-contained file (images inlined as base64 PNG data URIs,
// a little CSS and JS, nothing fetched) that shows, failures first, each case's golden, new
// image and heat map, a wipe and a flicker comparison, and the numbers against the tolerance.
#include <string>
#include <vector>

#include "io/check_report.hpp"

namespace moire {

// The colours a status paints its banner with (and the page's summary bar, by the worst case):
// the browser test finds them in a screenshot.
inline constexpr const char* kFailColour = "#c8102e";
inline constexpr const char* kErrorColour = "#e87800";
inline constexpr const char* kPassColour = "#1e8c3c";

// Failed and errored cases first, each group in manifest order (a stable partition).
std::vector<CheckCase> failuresFirst(std::vector<CheckCase> cases);

// The page. Reads each case's PNG files (goldenPng, newPng, heatPng) to inline them; a file that
// cannot be read is shown as missing. `manifest` and `seconds` go into the summary.
std::string htmlReport(const std::vector<CheckCase>& cases, const std::string& manifest,
                       double seconds);

}  // namespace moire
