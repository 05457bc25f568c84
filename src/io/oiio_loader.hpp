#pragma once
// Opens libmoire_oiio.so (oiio_module.hpp) on first use, so that a `moire` process that reads and
// writes only PNG and JPEG never loads OpenImageIO.
#include <string>

#include "io/oiio_module.hpp"

namespace moire {

// The module, opened on the first call from the first of: $MOIRE_OIIO_MODULE (a path; when set
// it is the only place tried), libmoire_oiio.so beside the running executable, ../lib/moire/
// beside it (the install layout), the build tree's copy. Throws InputError naming `forFile` and
// what needed the module, with every place tried and dlopen's reason, when none loads.
const oiio::Api& oiioModule(const std::string& forFile, const std::string& need);

// One attempt at `path`: the module's interface, or nullptr with the reason in `*error` (cannot
// be opened, no moire_oiio_api symbol, another ABI version). Exposed for tests.
const oiio::Api* tryLoadOiioModule(const std::string& path, std::string* error);

}  // namespace moire
