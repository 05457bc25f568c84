#pragma once
// `moire check`'s JUnit XML: the de-facto format CI systems (GitLab, Jenkins, GitHub test
// reporters) read: one <testsuite> per manifest, one <testcase> per entry and backend, with
// <failure> for a render outside its tolerance and <error> for one that could not be checked.
#include <string>
#include <vector>

#include "io/check_report.hpp"

namespace moire {

// `suite` names the <testsuite> (the manifest); `seconds` is the whole run's time.
std::string junitXml(const std::vector<CheckCase>& cases, const std::string& suite, double seconds);

// Text with &, <, >, " and ' escaped, and characters XML 1.0 does not allow (control
// characters other than tab, LF and CR) replaced by '?'. Also used by the HTML report.
std::string xmlEscape(const std::string& text);

}  // namespace moire
