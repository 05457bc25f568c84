#include "io/atomic_file.hpp"

#include <fstream>

#include "core/error.hpp"

namespace fs = std::filesystem;

namespace moire {

void writeFileAtomically(const fs::path& path, const std::string& bytes) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw InputError(path.string(), "", "cannot open for writing");
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!f) {
      f.close();
      fs::remove(tmp);
      throw InputError(path.string(), "", "write failed");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp);
    throw InputError(path.string(), "", "cannot rename the temporary file: " + ec.message());
  }
}

}  // namespace moire
