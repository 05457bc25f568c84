#include "io/html_report.hpp"

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "io/base64.hpp"
#include "io/junit_report.hpp"

namespace moire {

namespace {

using Status = CheckCase::Status;

const char* statusWord(Status s) {
  return s == Status::Pass ? "PASS" : s == Status::Fail ? "FAIL" : "ERROR";
}
const char* statusClass(Status s) {
  return s == Status::Pass ? "pass" : s == Status::Fail ? "fail" : "error";
}

std::string num(double v, int precision = 4) {
  std::ostringstream s;
  s << std::setprecision(precision) << v;
  return s.str();
}

// A PNG file as a data URI; "" when it cannot be read.
std::string pngDataUri(const std::string& path) {
  if (path.empty()) return "";
  std::ifstream f(path, std::ios::binary);
  if (!f) return "";
  std::ostringstream s;
  s << f.rdbuf();
  return "data:image/png;base64," + base64Encode(s.str());
}

// Pixel-exact scaling: small goldens are enlarged without smoothing, so single pixels show.
const char* kStyle = R"(
body { margin: 0; font: 14px/1.4 sans-serif; background: #f4f4f4; color: #111; }
#summary { height: 48px; line-height: 48px; padding: 0 16px; color: #fff; font-size: 18px; }
.case { margin: 12px; background: #fff; border: 1px solid #ccc; }
.case h2 { margin: 0; height: 36px; line-height: 36px; padding: 0 12px; font-size: 16px;
           color: #fff; }
.fail-bg { background: FAIL; } .error-bg { background: ERROR; } .pass-bg { background: PASS; }
.why { margin: 8px 12px; white-space: pre-wrap; font-family: monospace; }
.images { display: flex; flex-wrap: wrap; gap: 12px; padding: 0 12px 12px; }
figure { margin: 0; }
figure img, .wipe { width: 256px; image-rendering: pixelated; display: block; }
figcaption { font-size: 12px; color: #444; }
.wipe { position: relative; }
.wipe .top { position: absolute; left: 0; top: 0; width: 100%; height: 100%;
             clip-path: inset(0 50% 0 0); }
.wipe .top img { width: 100%; }
.wipe input { width: 256px; }
table { border-collapse: collapse; margin: 0 12px 12px; font-size: 13px; }
td, th { border: 1px solid #ddd; padding: 2px 8px; text-align: left; }
)";

// Builds each case's wipe (the new image over the golden, cut at the slider) and flicker (the
// two alternating every 500 ms; a click pauses) from the case's golden and new <img>, so the
// page carries each image once.
const char* kScript = R"(
document.querySelectorAll('.case').forEach(function (c) {
  var g = c.querySelector('img.golden'), n = c.querySelector('img.new');
  if (!g || !n) return;
  var w = c.querySelector('.wipe'), top = w.querySelector('.top');
  w.querySelector('img.under').src = g.src;
  top.querySelector('img').src = n.src;
  var r = c.querySelector('input.wipe-pos');
  r.oninput = function () { top.style.clipPath = 'inset(0 ' + (100 - r.value) + '% 0 0)'; };
  var f = c.querySelector('img.flicker'), cap = c.querySelector('.flicker-what'), on = 0;
  function show() { f.src = on ? n.src : g.src; cap.textContent = on ? 'new' : 'golden'; }
  function tick() { on = 1 - on; show(); }
  show();
  var t = setInterval(tick, 500);
  f.onclick = function () {
    if (t) { clearInterval(t); t = 0; } else { t = setInterval(tick, 500); }
  };
  c.setAttribute('data-compare-ready', '1');
});
document.body.setAttribute('data-ready', '1');
)";

std::string style() {
  std::string s = kStyle;
  for (const auto& [key, colour] :
       {std::pair{"FAIL", kFailColour}, {"ERROR", kErrorColour}, {"PASS", kPassColour}})
    s.replace(s.find(key), std::string(key).size(), colour);
  return s;
}

void row(std::ostringstream& h, const std::string& key, const std::string& value) {
  h << "<tr><th>" << xmlEscape(key) << "</th><td>" << xmlEscape(value) << "</td></tr>\n";
}

void numbersTable(std::ostringstream& h, const CheckCase& c) {
  h << "<table>\n";
  if (const auto& m = c.metrics) {
    row(h, "max abs",
        num(m->maxAbs) + " at (" + std::to_string(m->worstX) + ", " + std::to_string(m->worstY) +
            "), channel " + std::to_string(m->worstChannel));
    row(h, "pixels over max_abs",
        std::to_string(m->failCount) + " (" + num(m->failPercent) + " %)");
    row(h, "mean abs / RMS", num(m->meanAbs) + " / " + num(m->rms));
    row(h, "PSNR", num(m->psnr) + " dB");
    row(h, "size", std::to_string(m->width) + " x " + std::to_string(m->height));
  }
  if (c.flip)
    row(h, "FLIP mean / p95 / max",
        num(c.flip->mean) + " / " + num(c.flip->p95) + " / " + num(c.flip->max));
  row(h, "tolerance", describeTolerance(c.tolerance));
  if (!c.tolerance.reason.empty()) row(h, "why this tolerance", c.tolerance.reason);
  row(h, "scene", c.scene);
  row(h, "golden", c.golden + (c.goldenUpdated ? " (written by --update in this run)" : ""));
  row(h, "time", num(c.seconds, 3) + " s");
  h << "</table>\n";
}

void figure(std::ostringstream& h, const std::string& uri, const std::string& cls,
            const std::string& caption) {
  h << "<figure>";
  if (uri.empty())
    h << "<div class=\"missing\">(no image)</div>";
  else
    h << "<img class=\"" << cls << "\" alt=\"" << cls << "\" src=\"" << uri << "\">";
  h << "<figcaption>" << xmlEscape(caption) << "</figcaption></figure>\n";
}

void caseSection(std::ostringstream& h, const CheckCase& c, size_t index) {
  h << "<section class=\"case " << statusClass(c.status) << "\" id=\"case-" << index << "\">\n"
    << "<h2 class=\"" << statusClass(c.status) << "-bg\">" << statusWord(c.status) << " "
    << xmlEscape(c.title()) << "</h2>\n";
  if (!c.message.empty()) h << "<p class=\"why\">" << xmlEscape(c.message) << "</p>\n";
  const std::string golden = pngDataUri(c.goldenPng), fresh = pngDataUri(c.newPng);
  if (!golden.empty() || !fresh.empty()) {
    h << "<div class=\"images\">\n";
    figure(h, golden, "golden", "golden");
    figure(h, fresh, "new", "new (" + c.backend + ")");
    if (!c.heatPng.empty())
      figure(h, pngDataUri(c.heatPng), "heat",
             "difference, white = " + num(c.heatScale) + " (black: none)");
    if (!golden.empty() && !fresh.empty())
      h << "<figure><div class=\"wipe\"><img class=\"under\" alt=\"golden\">"
        << "<div class=\"top\"><img alt=\"new\"></div></div>"
        << "<input class=\"wipe-pos\" type=\"range\" min=\"0\" max=\"100\" value=\"50\">"
        << "<figcaption>wipe: new (left) over golden (right)</figcaption></figure>\n"
        << "<figure><img class=\"flicker\" alt=\"flicker\"><figcaption>flicker (click to "
        << "pause): <span class=\"flicker-what\"></span></figcaption></figure>\n";
    h << "</div>\n";
  }
  numbersTable(h, c);
  h << "</section>\n";
}

}  // namespace

std::vector<CheckCase> failuresFirst(std::vector<CheckCase> cases) {
  std::stable_partition(cases.begin(), cases.end(),
                        [](const CheckCase& c) { return c.status != Status::Pass; });
  return cases;
}

std::string htmlReport(const std::vector<CheckCase>& cases, const std::string& manifest,
                       double seconds) {
  size_t counts[3] = {0, 0, 0};  // pass, fail, error
  for (const CheckCase& c : cases) ++counts[static_cast<int>(c.status)];
  const Status worst = counts[2] ? Status::Error : counts[1] ? Status::Fail : Status::Pass;
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>moire check: "
    << xmlEscape(manifest) << "</title>\n<style>" << style() << "</style></head>\n<body>\n"
    << "<header id=\"summary\" class=\"" << statusClass(worst) << "-bg\">moire check: " << counts[1]
    << " failed, " << counts[2] << " errors, " << counts[0] << " passed &mdash; "
    << xmlEscape(manifest) << ", " << num(seconds, 3) << " s</header>\n<main>\n";
  const std::vector<CheckCase> ordered = failuresFirst(cases);
  for (size_t i = 0; i < ordered.size(); ++i) caseSection(h, ordered[i], i);
  h << "</main>\n<script>" << kScript << "</script>\n</body></html>\n";
  return h.str();
}

}  // namespace moire
