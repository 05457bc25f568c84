#pragma once
// The result of one `moire check` case (a manifest entry on one backend), as the JUnit and the
// HTML reports show it. Plain data: io/junit_report and io/html_report format it.
#include <optional>
#include <string>
#include <vector>

#include "io/compare.hpp"
#include "io/flip.hpp"
#include "io/tolerance.hpp"

namespace moire {

struct CheckCase {
  enum class Status { Pass, Fail, Error };
  std::string name;  // the entry's name
  std::string backend;
  std::string scene, golden;  // as the manifest resolved them
  Status status = Status::Error;
  // Fail: the limits broken, one per line; Error: the one-line error (file and field).
  std::string message;
  std::optional<CompareMetrics> metrics;
  std::optional<FlipStats> flip;
  Tolerance tolerance;
  bool goldenUpdated = false;  // `--update` wrote the golden in this run
  double seconds = 0.0;        // load + render + compare
  // PNG files for the report (8-bit sRGB, as `moire render` writes them); "" when absent.
  std::string goldenPng, newPng, heatPng;
  double heatScale = 0.0;  // the difference shown as white in the heat map
  // "name [backend]": the case's name in both reports.
  std::string title() const { return name + " [" + backend + "]"; }
};

}  // namespace moire
