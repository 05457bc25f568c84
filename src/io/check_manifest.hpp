#pragma once
// The `moire check` manifest (JSON; docs/TESTING.md "Golden images" describes every field):
// entries of scene, backends, size, `--set` overrides, golden image and tolerance. Paths are
// relative to the manifest's folder. A bad manifest throws InputError naming the manifest and
// the field (e.g. "entries[2].tolerance.max_abs").
#include <string>
#include <vector>

#include "io/tolerance.hpp"

namespace moire {

struct CheckEntry {
  std::string name;                    // unique in the manifest; default: the scene's file stem
  std::string field;                   // "entries[3]", for messages
  std::string scene;                   // scene file or glTF, resolved against the manifest
  std::string golden;                  // .png or .exr, resolved against the manifest
  std::vector<std::string> backends;   // "gpu", "cpu"; each one is a case
  std::string goldenFrom;              // the backend `--update` renders the golden with
  std::string size;                    // "WIDTHxHEIGHT" or ""
  std::vector<std::string> overrides;  // "key=value", as `moire render --set`
  Tolerance tolerance;
};

struct CheckManifest {
  std::string path;
  std::vector<CheckEntry> entries;
};

CheckManifest loadCheckManifest(const std::string& path);
// The manifest held in memory; `path` names it in messages and is what relative paths are
// resolved against.
CheckManifest parseCheckManifest(const std::string& jsonText, const std::string& path);

}  // namespace moire
