#include "io/flip.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/error.hpp"
#include "io/image_io.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace moire {

namespace {

bool isExecutable(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

// A fresh folder under the system's temporary directory, removed by the destructor.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "moire-flip-XXXXXX").string();
    std::vector<char> buf(tmpl.begin(), tmpl.end());
    buf.push_back('\0');
    if (!::mkdtemp(buf.data()))
      throw InputError(tmpl, "",
                       std::string("cannot create a temporary folder: ") + std::strerror(errno));
    path = buf.data();
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

// Runs argv[0] with the arguments as given (posix_spawn: no shell, no expansion), stdout and
// stderr into `log`. Returns the exit status, or -1 when it did not exit normally.
int runProcess(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return -1;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// "Mean: 0.234431" in flip's --textfile output.
std::optional<double> field(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(name + ":", 0) == 0) return std::strtod(line.c_str() + name.size() + 1, nullptr);
  return std::nullopt;
}

ImageF clamped(const ImageF& img) {
  ImageF out = img;
  for (float& v : out.pixels) v = std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f);
  for (size_t i = 3; i < out.pixels.size(); i += 4) out.pixels[i] = 1.0f;  // FLIP ignores alpha
  return out;
}

}  // namespace

std::optional<std::string> findFlip() {
  if (const char* env = std::getenv("MOIRE_FLIP"); env && *env) {
    if (isExecutable(env)) return std::string(env);
    return std::nullopt;
  }
#ifdef MOIRE_FLIP_DEFAULT
  if (isExecutable(MOIRE_FLIP_DEFAULT)) return std::string(MOIRE_FLIP_DEFAULT);
#endif
  if (const char* path = std::getenv("PATH")) {
    std::istringstream dirs(path);
    std::string d;
    while (std::getline(dirs, d, ':'))
      if (!d.empty() && isExecutable(fs::path(d) / "flip")) return (fs::path(d) / "flip").string();
  }
  return std::nullopt;
}

FlipStats flipCompare(const ImageF& reference, const ImageF& test) {
  if (reference.width != test.width || reference.height != test.height)
    throw InputError("", "flip",
                     "image sizes differ: " + std::to_string(reference.width) + "x" +
                         std::to_string(reference.height) + " and " + std::to_string(test.width) +
                         "x" + std::to_string(test.height));
  const std::optional<std::string> exe = findFlip();
  if (!exe)
    throw InputError("flip", "",
                     "NVIDIA FLIP not found: run tools/dev setup (it installs flip-evaluator into "
                     ".venv/) or set MOIRE_FLIP");
  TempDir dir;
  const fs::path ref = dir.path / "reference.png", tst = dir.path / "test.png";
  writeImage(clamped(reference), ref.string());
  writeImage(clamped(test), tst.string());
  // -nm: the error map in grey (value = error * 255), -txt: the pooled values as text.
  const std::vector<std::string> args = {
      *exe, "-r",    ref.string(), "-t",   tst.string(), "-d", dir.path.string(),
      "-b", "error", "-nm",        "-txt", "-v",         "0"};
  const fs::path log = dir.path / "log.txt";
  const int rc = runProcess(args, log);
  const fs::path txt = dir.path / "error.txt", map = dir.path / "error.png";
  if (rc != 0 || !fs::exists(txt) || !fs::exists(map))
    throw InputError(*exe, "", "flip failed (exit " + std::to_string(rc) + "): " + slurp(log));
  const std::string text = slurp(txt);
  const std::optional<double> mean = field(text, "Mean"), max = field(text, "Max");
  if (!mean || !max) throw InputError(txt.string(), "", "no Mean/Max in flip's output: " + text);
  const Image errors = readImage8(map.string());
  std::vector<uint8_t> e;
  e.reserve(static_cast<size_t>(errors.width) * static_cast<size_t>(errors.height));
  for (size_t i = 0; i < errors.data.size(); i += 4) e.push_back(errors.data[i]);
  FlipStats s;
  s.mean = *mean;
  s.max = *max;
  if (!e.empty()) {
    const size_t k = static_cast<size_t>(0.95 * static_cast<double>(e.size() - 1));
    std::nth_element(e.begin(), e.begin() + static_cast<std::ptrdiff_t>(k), e.end());
    s.p95 = e[k] / 255.0;
  }
  return s;
}

}  // namespace moire
