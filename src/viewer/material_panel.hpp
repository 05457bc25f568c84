#pragma once
// The panel's shader-made material effects: for every material of the scene document with a
// `procedural` or `relief` block (docs/SCENE_FORMAT.md), its main fields as widgets -- the
// procedural filter (point-sampled or analytically prefiltered) and scale; the relief method,
// depth scale, march steps, self-shadowing and silhouettes. Edits change the document's
// materials block, which the viewer re-parses and reloads the glTF with (as a scene file's
// materials block is applied), so the panel can only produce blocks the parser accepts. A
// material whose block comes from the glTF's extras alone is listed, not edited: its fields
// (the relief's glTF texture index) live in the glTF.
#include <nlohmann/json.hpp>

namespace moire::viewer {

// Returns true when `doc` changed.
bool materialWidgets(nlohmann::json& doc);

}  // namespace moire::viewer
