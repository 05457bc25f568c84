#include "app/check_cmd.hpp"

#include <chrono>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "app/render_scene.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/check_manifest.hpp"
#include "io/compare.hpp"
#include "io/flip.hpp"
#include "io/html_report.hpp"
#include "io/image_io.hpp"
#include "io/junit_report.hpp"

namespace fs = std::filesystem;

namespace moire {

namespace {

struct CheckArgs {
  std::string manifest, outDir, junit, html;
  bool update = false;
  std::optional<int> device;
  int threads = 0;
};
CheckArgs gArgs;
CLI::App* gCommand = nullptr;

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// What the manifest parser leaves to moire's own checks: sizes as --size reads them, FLIP only
// where the `flip` command exists. Errors name the manifest and the entry's field.
void checkManifestAgainstTools(const CheckManifest& m) {
  for (const CheckEntry& e : m.entries) {
    try {
      if (!e.size.empty()) sizeOverrides(e.size, "size");
    } catch (const InputError& err) {
      throw InputError(m.path, e.field + ".size",
                       std::string(err.what()).substr(err.field().size() + 2));
    }
    if (e.tolerance.maxFlip && !findFlip())
      throw InputError(m.path, e.field + ".tolerance.max_flip",
                       "needs the `flip` command (pip install flip-evaluator; tools/dev setup "
                       "installs it into .venv/), or set MOIRE_FLIP");
  }
}

// The render as it would be stored as a golden (8-bit sRGB for .png, float for .exr), read back
// as the golden is read: both sides of the comparison went through the same file format.
ImageF storedAs(const ImageF& image, const std::string& path) {
  writeImage(image, path);
  return readImageLinear(path);
}

// One case: `image` (rendered on c.backend) against the golden.
void judge(CheckCase& c, const ImageF& image, const std::string& stem) {
  const bool exr = fs::path(c.golden).extension() == ".exr";
  const ImageF fresh = storedAs(image, stem + (exr ? ".exr" : ".png"));
  c.newPng = stem + ".png";
  if (exr) writeImage(fresh, c.newPng);
  if (std::error_code ec; !fs::is_regular_file(c.golden, ec))
    throw InputError(c.golden, "", "golden image not found (moire check --update writes it)");
  const ImageF golden = readImageLinear(c.golden);
  c.goldenPng = c.golden;
  if (exr) writeImage(golden, c.goldenPng = stem + ".golden.png");
  if (golden.width != fresh.width || golden.height != fresh.height) {
    c.status = CheckCase::Status::Fail;
    c.message = "the render is " + std::to_string(fresh.width) + "x" +
                std::to_string(fresh.height) + ", the golden " + std::to_string(golden.width) +
                "x" + std::to_string(golden.height);
    return;
  }
  c.metrics = compareImages(golden, fresh, c.tolerance.maxAbs, c.golden, "render");
  if (c.tolerance.maxFlip) c.flip = flipCompare(golden, fresh);
  // White in the heat map: the tolerance's max_abs (white is over it), else the largest one.
  c.heatScale = c.tolerance.maxAbs > 0 ? c.tolerance.maxAbs
                                       : (c.metrics->maxAbs > 0 ? c.metrics->maxAbs : 1.0);
  c.heatPng = stem + ".heat.png";
  writeImage(differenceHeatmap(golden, fresh, c.heatScale), c.heatPng);
  const std::vector<std::string> broken = toleranceFailures(c.tolerance, *c.metrics, c.flip);
  c.status = broken.empty() ? CheckCase::Status::Pass : CheckCase::Status::Fail;
  for (const std::string& b : broken) c.message += (c.message.empty() ? "" : "\n") + b;
}

// The one line an error is: its file and field, with the case it belongs to.
std::string errorLine(const CheckCase& c, const std::exception& e) {
  return c.title() + ": " + e.what();
}

// Renders the entry on each backend and judges it; with --update, writes the golden first.
// Every error is its case's (or, before any backend, every case's): it stops nothing else.
std::vector<CheckCase> runEntry(RendererPool& pool, const CheckEntry& e, const fs::path& images) {
  std::vector<CheckCase> cases;
  for (const std::string& b : e.backends) {
    CheckCase c;
    c.name = e.name;
    c.backend = b;
    c.scene = e.scene;
    c.golden = e.golden;
    c.tolerance = e.tolerance;
    cases.push_back(c);
  }
  std::vector<std::string> overrides = e.overrides;
  if (!e.size.empty())
    for (const std::string& s : sizeOverrides(e.size)) overrides.push_back(s);
  std::optional<LoadedScene> loaded;
  std::optional<ImageF> goldenRender;  // the golden_from render, when --update made it
  for (CheckCase& c : cases) {
    const auto t0 = Clock::now();
    try {
      if (!loaded) loaded = loadSceneForRender(e.scene, overrides);
      if (gArgs.update && !goldenRender) {
        goldenRender = renderLoadedScene(pool.get(e.goldenFrom), *loaded);
        if (const fs::path dir = fs::path(e.golden).parent_path(); !dir.empty())
          fs::create_directories(dir);
        writeImage(*goldenRender, e.golden);  // temporary name, then rename
        std::cout << "updated " << e.golden << " (" << e.name << ", " << e.goldenFrom << ")\n";
        for (CheckCase& u : cases) u.goldenUpdated = true;
      }
      const ImageF image = c.backend == e.goldenFrom && goldenRender
                               ? *goldenRender
                               : renderLoadedScene(pool.get(c.backend), *loaded);
      judge(c, image, (images / (e.name + "." + c.backend)).string());
    } catch (const std::exception& err) {  // InputError, DeviceError, a file system error
      c.message = errorLine(c, err);
    }
    if (!c.message.empty() && c.status == CheckCase::Status::Error)
      std::cerr << "moire: error: " << c.message << "\n";
    c.seconds = secondsSince(t0);
  }
  return cases;
}

// -o is a folder or not there yet; the reports, written last, fail now if their folder is missing.
void checkOutputPaths() {
  if (std::error_code ec; fs::exists(gArgs.outDir, ec) && !fs::is_directory(gArgs.outDir, ec))
    throw InputError(gArgs.outDir, "-o", "is a file, not a folder");
  for (const auto& [path, flag] : {std::pair{gArgs.junit, "--junit"}, {gArgs.html, "--html"}}) {
    const fs::path dir = fs::path(path).parent_path();
    if (std::error_code ec; !path.empty() && !dir.empty() && !fs::is_directory(dir, ec))
      throw InputError(path, flag, "folder '" + dir.string() + "' does not exist");
  }
}

void printCase(const CheckCase& c) {
  if (c.status == CheckCase::Status::Error) return;  // already on stderr
  std::cout << (c.status == CheckCase::Status::Pass ? "PASS " : "FAIL ") << c.title();
  if (c.metrics)
    std::cout << ": max abs " << c.metrics->maxAbs << ", " << c.metrics->failPercent << " % over "
              << c.tolerance.maxAbs << ", PSNR " << c.metrics->psnr << " dB";
  if (c.flip) std::cout << ", FLIP " << c.flip->mean;
  std::cout << "\n";
  if (c.status != CheckCase::Status::Fail) return;
  std::string why = "  " + c.message;  // one broken limit per line, indented under the case
  for (size_t at = 0; (at = why.find('\n', at)) != std::string::npos; at += 3)
    why.insert(at + 1, "  ");
  std::cout << why << "\n";
}

}  // namespace

CLI::App* addCheckCommand(CLI::App& app) {
  auto* c = app.add_subcommand(
      "check",
      "Golden-image checks: render a manifest's scenes, compare with their goldens, write a "
      "JUnit XML and an HTML report (exit 0 pass, 1 a mismatch, 2 an error)");
  c->add_option("manifest", gArgs.manifest, "The manifest (JSON; docs/TESTING.md)")->required();
  c->add_option("-o,--out", gArgs.outDir, "Folder for junit.xml, report.html and images/")
      ->required();
  c->add_option("--junit", gArgs.junit, "JUnit XML file (default OUT/junit.xml)");
  c->add_option("--html", gArgs.html, "HTML report (default OUT/report.html)");
  c->add_flag("--update", gArgs.update,
              "Write every golden from its entry's golden_from backend, then check");
  c->add_option("--device", gArgs.device, "Vulkan device index (see `moire info`)");
  c->add_option("--threads", gArgs.threads, "CPU reference threads (0: all cores)")
      ->check(CLI::NonNegativeNumber);
  gCommand = c;
  return c;
}

int runCheckCommand() {
  if (!gCommand || !*gCommand) return -1;
  const auto t0 = Clock::now();
  const CheckManifest m = loadCheckManifest(gArgs.manifest);
  checkManifestAgainstTools(m);
  checkOutputPaths();
  const fs::path out(gArgs.outDir), images = out / "images";
  fs::create_directories(images);
  RendererPool pool(gArgs.device, gArgs.threads);
  std::vector<CheckCase> cases;
  for (const CheckEntry& e : m.entries)
    for (CheckCase& c : runEntry(pool, e, images)) {
      printCase(c);
      cases.push_back(std::move(c));
    }
  const double seconds = secondsSince(t0);
  const std::string junit = gArgs.junit.empty() ? (out / "junit.xml").string() : gArgs.junit;
  const std::string html = gArgs.html.empty() ? (out / "report.html").string() : gArgs.html;
  writeFileAtomically(junit, junitXml(cases, m.path, seconds));
  writeFileAtomically(html, htmlReport(cases, m.path, seconds));
  size_t failed = 0, errors = 0;
  for (const CheckCase& c : cases) {
    failed += c.status == CheckCase::Status::Fail;
    errors += c.status == CheckCase::Status::Error;
  }
  std::cout << "moire check: " << cases.size() - failed - errors << " passed, " << failed
            << " failed, " << errors << " errors; " << html << ", " << junit << "\n";
  return errors ? 2 : failed ? 1 : 0;
}

}  // namespace moire
