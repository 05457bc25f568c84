#pragma once
// The CPU reference of the post-processing pass (docs/techniques/fxaa.md "What it is"): FXAA
// 3.11's quality algorithm and the HUD overlay, written from the published description (Lottes,
// "FXAA 3.11", 2011) independently of shaders/fxaa.frag. Input and output are the renderers'
// linear float RGBA; the FXAA itself works on the sRGB-encoded image.
#include "core/image.hpp"
#include "core/settings.hpp"

namespace moire::ref {

// The whole pass as the renderers run it: FXAA (when s.method is Fxaa), then the overlay (when
// s.overlay). Returns `linear` unchanged when neither is on. `depth` (red channel) feeds SMAA's
// depth edge detection (ref/smaa.hpp).
ImageF postProcess(const ImageF& linear, const PostSettings& s, const ImageF* depth = nullptr);

// FXAA alone. Pixels FXAA leaves alone (early exit or a zero offset) are copied bit for bit;
// alpha is always passed through.
ImageF fxaa(const ImageF& linear, const FxaaSettings& s);

// Draws the HUD (core/post.hpp hudLayout) over `image`, opaque, after any AA.
void compositeOverlay(ImageF& image, const std::string& text);

}  // namespace moire::ref
