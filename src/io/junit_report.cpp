#include "io/junit_report.hpp"

#include <sstream>

namespace moire {

std::string xmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // XML 1.0 section 2.2 (Char): below 0x20 only tab, LF and CR are characters.
        out +=
            static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r' ? '?' : c;
    }
  }
  return out;
}

namespace {

// The numbers of a compared case, for <system-out> and the failure's body.
std::string caseDetails(const CheckCase& c) {
  std::ostringstream s;
  s << "scene " << c.scene << "\ngolden " << c.golden << "\ntolerance "
    << describeTolerance(c.tolerance);
  if (!c.tolerance.reason.empty()) s << " (" << c.tolerance.reason << ")";
  s << "\n";
  if (c.metrics) s << c.metrics->toText();
  if (c.flip) s << "mean FLIP " << c.flip->mean << ", 95th percentile " << c.flip->p95 << "\n";
  if (c.goldenUpdated) s << "golden updated (--update)\n";
  return s.str();
}

// The message attribute is one line (attribute values' line breaks become spaces when read).
std::string oneLine(std::string s) {
  for (size_t at; (at = s.find('\n')) != std::string::npos;) s.replace(at, 1, "; ");
  return s;
}

void writeCase(std::ostringstream& x, const CheckCase& c, const std::string& classname) {
  x << "    <testcase classname=\"" << xmlEscape(classname) << "\" name=\"" << xmlEscape(c.title())
    << "\" file=\"" << xmlEscape(c.scene) << "\" time=\"" << c.seconds << "\">\n";
  const std::string details = xmlEscape(caseDetails(c));
  if (c.status == CheckCase::Status::Fail) {
    x << "      <failure type=\"tolerance\" message=\"" << xmlEscape(oneLine(c.message)) << "\">"
      << xmlEscape(c.message) << "\n"
      << details << "</failure>\n";
  } else if (c.status == CheckCase::Status::Error) {
    x << "      <error type=\"error\" message=\"" << xmlEscape(oneLine(c.message)) << "\">"
      << xmlEscape(c.message) << "</error>\n";
  }
  x << "      <system-out>" << details << "</system-out>\n    </testcase>\n";
}

}  // namespace

std::string junitXml(const std::vector<CheckCase>& cases, const std::string& suite,
                     double seconds) {
  size_t failures = 0, errors = 0;
  for (const CheckCase& c : cases) {
    failures += c.status == CheckCase::Status::Fail;
    errors += c.status == CheckCase::Status::Error;
  }
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<testsuites name=\"moire check\" tests=\"" << cases.size() << "\" failures=\"" << failures
    << "\" errors=\"" << errors << "\" time=\"" << seconds << "\">\n"
    << "  <testsuite name=\"" << xmlEscape(suite) << "\" tests=\"" << cases.size()
    << "\" failures=\"" << failures << "\" errors=\"" << errors << "\" skipped=\"0\" time=\""
    << seconds << "\">\n";
  for (const CheckCase& c : cases) writeCase(x, c, "moire.check");
  x << "  </testsuite>\n</testsuites>\n";
  return x.str();
}

}  // namespace moire
