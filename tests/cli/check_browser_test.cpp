// `moire check`'s HTML report in a real browser: Debian's chromium, headless, takes a screenshot
// of a report with one failing and one passing case (the failing one second in the manifest),
// and the test finds in its pixels the failure banner above the pass banner, the failing case's
// golden, new image and its wipe (which the page's script builds) between the two, and the
// passing case's images below its banner. No mock: the page is what `moire check` wrote.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/html_report.hpp"
#include "io/image_io.hpp"
#include "run_moire.hpp"
#include "support/test_env.hpp"

namespace fs = std::filesystem;

namespace {

struct Rgb {
  int r, g, b;
};
Rgb parseColour(const char* hex) {  // "#rrggbb"
  const long v = std::strtol(hex + 1, nullptr, 16);
  return {static_cast<int>(v >> 16 & 255), static_cast<int>(v >> 8 & 255),
          static_cast<int>(v & 255)};
}

bool near(const moire::Image& im, int x, int y, Rgb c, int tol) {
  const uint8_t* p =
      &im.data[(static_cast<size_t>(y) * static_cast<size_t>(im.width) + static_cast<size_t>(x)) *
               4];
  return std::abs(p[0] - c.r) <= tol && std::abs(p[1] - c.g) <= tol && std::abs(p[2] - c.b) <= tol;
}
Rgb at(const moire::Image& im, int x, int y) {
  const uint8_t* p =
      &im.data[(static_cast<size_t>(y) * static_cast<size_t>(im.width) + static_cast<size_t>(x)) *
               4];
  return {p[0], p[1], p[2]};
}

// Rows of the screenshot more than half filled with `c` (a banner), in order.
std::vector<int> bannerRows(const moire::Image& shot, Rgb c) {
  std::vector<int> rows;
  for (int y = 0; y < shot.height; ++y) {
    int n = 0;
    for (int x = 0; x < shot.width; ++x) n += near(shot, x, y, c, 0);
    if (n > shot.width / 2) rows.push_back(y);
  }
  return rows;
}

// Where `img` appears in the screenshot enlarged k times (each pixel a k x k block; the report
// shows images pixelated), judged at each block's centre; the topmost, then leftmost, match.
// +-3 levels: the browser's colour conversion of the PNG may round differently.
std::optional<std::pair<int, int>> findScaled(const moire::Image& shot, const moire::Image& img,
                                              int k) {
  for (int y0 = 0; y0 + k * img.height <= shot.height; ++y0)
    for (int x0 = 0; x0 + k * img.width <= shot.width; ++x0) {
      bool all = true;
      for (int j = 0; j < img.height && all; ++j)
        for (int i = 0; i < img.width && all; ++i)
          all = near(shot, x0 + k * i + k / 2, y0 + k * j + k / 2, at(img, i, j), 3);
      if (all) return std::pair{x0, y0};
    }
  return std::nullopt;
}

// The failing case's wipe as the script sets it up: the new image left of the middle, the
// golden right of it.
moire::Image wipeOf(const moire::Image& fresh, const moire::Image& golden) {
  moire::Image w = fresh;
  for (int y = 0; y < w.height; ++y)
    for (int x = w.width / 2; x < w.width; ++x)
      for (int c = 0; c < 4; ++c) {
        const size_t i =
            (static_cast<size_t>(y) * static_cast<size_t>(w.width) + static_cast<size_t>(x)) * 4 +
            static_cast<size_t>(c);
        w.data[i] = golden.data[i];
      }
  return w;
}

TEST(CheckBrowser, TheReportShowsTheFailingCaseFirstWithItsImages) {
  if (std::system("command -v chromium >/dev/null 2>&1") != 0) {
    if (moire::test::inCi()) FAIL() << "chromium is not installed (tools/dev setup installs it)";
    GTEST_SKIP() << "chromium is not installed (apt-get install chromium)";
  }
  const fs::path dir = moire::test::freshWorkDir();
  const std::string scenes = moire::test::sourceDir() + "/scenes/";
  ASSERT_EQ(
      moire::test::runMoire(dir, "render '" + scenes + "aa_wheel.json' --size 32x16 -o wheel.png")
          .code,
      0);
  moire::ImageF magenta(32, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) magenta.set(x, y, {1.0f, 0.0f, 1.0f, 1.0f});
  moire::writeImage(magenta, (dir / "magenta.png").string());
  std::ofstream(dir / "m.json")
      << R"({"moire_check": 1, "entries": [
    {"name": "wheel", "scene": ")"
      << scenes << R"(aa_wheel.json", "size": "32x16", "golden": "wheel.png"},
    {"name": "floor", "scene": ")"
      << scenes << R"(checker_floor.json", "size": "32x32", "golden": "magenta.png"}]})";
  const auto r = moire::test::runMoire(dir, "check m.json -o out");
  ASSERT_EQ(r.code, 1) << r.out << r.err;

  const std::string cmd = "cd '" + dir.string() +
                          "' && chromium --headless --disable-gpu --no-sandbox --hide-scrollbars "
                          "--force-device-scale-factor=1 --user-data-dir=chromium-profile "
                          "--window-size=1400,1600 --screenshot=shot.png out/report.html "
                          ">chromium.log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "see " << (dir / "chromium.log");
  const moire::Image shot = moire::readImage8((dir / "shot.png").string());
  const std::vector<int> fail = bannerRows(shot, parseColour(moire::kFailColour));
  const std::vector<int> pass = bannerRows(shot, parseColour(moire::kPassColour));
  ASSERT_FALSE(pass.empty()) << "no pass banner in " << (dir / "shot.png");
  // The summary bar (the worst status: failed) is at the top; the first case's banner below it.
  ASSERT_FALSE(fail.empty());
  EXPECT_EQ(fail.front(), 0) << "the summary bar is red";
  int failBanner = -1;
  for (size_t i = 1; i < fail.size(); ++i)
    if (fail[i] != fail[i - 1] + 1 && failBanner < 0) failBanner = fail[i];
  ASSERT_GT(failBanner, 0) << "no failure banner below the summary";
  EXPECT_LT(failBanner, pass.front()) << "the failing case comes first";

  const int k = 256 / 32;  // the report shows images 256 px wide
  const moire::Image golden = moire::readImage8((dir / "magenta.png").string());
  const moire::Image fresh = moire::readImage8((dir / "out/images/floor.gpu.png").string());
  const moire::Image wheel = moire::readImage8((dir / "wheel.png").string());
  for (const auto& [name, img] : {std::pair{"golden", &golden}, {"new image", &fresh}}) {
    const auto p = findScaled(shot, *img, k);
    ASSERT_TRUE(p) << "the failing case's " << name << " is not on the page";
    EXPECT_GT(p->second, failBanner) << name;
    EXPECT_LT(p->second, pass.front()) << name;
  }
  const auto w = findScaled(shot, wipeOf(fresh, golden), k);
  ASSERT_TRUE(w) << "no wipe (new left, golden right): the page's script did not run";
  EXPECT_LT(w->second, pass.front());
  const auto p = findScaled(shot, wheel, k);
  ASSERT_TRUE(p) << "the passing case's images are not on the page";
  EXPECT_GT(p->second, pass.front());
}

}  // namespace
