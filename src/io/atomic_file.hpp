#pragma once
// Writing a file so that readers see the old file or the complete new one, never a part: the
// bytes go to PATH.tmp, which is renamed over PATH (rename(2) replaces atomically).
#include <filesystem>
#include <string>

namespace moire {

// Throws InputError naming `path` when it cannot be written (the temporary file is removed).
void writeFileAtomically(const std::filesystem::path& path, const std::string& bytes);

}  // namespace moire
