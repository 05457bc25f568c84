#pragma once
// The CPU reference of SMAA 1x (docs/techniques/smaa.md), written from the paper (Jimenez et
// al., "SMAA: Enhanced Subpixel Morphological Antialiasing", 2012) and the reference
// implementation's documented behaviour, independently of shaders/smaa_*.comp. Both paths read
// the tables of core/smaa.hpp. Input and output are the renderers' linear float RGBA.
#include "core/image.hpp"
#include "core/settings.hpp"

namespace moire::ref {

// Pass 1: r = 1 where the pixel has an edge on its left side, g = 1 on its top side (b = a = 0).
// Luma and colour modes work on the input quantised to 8-bit sRGB levels; depth mode on `depth`'s
// red channel (required then: std::invalid_argument without it).
ImageF smaaEdges(const ImageF& linear, const SmaaSettings& s, const ImageF* depth = nullptr);
// Pass 2: per pixel, r / g the near / far side weights of the horizontal line on its top edge,
// b / a those of the vertical line on its left edge (core/smaa.hpp smaaAreaTable).
ImageF smaaWeights(const ImageF& edges, const SmaaSettings& s);
// Pass 3: neighbourhood blending of `linear` with the weights; alpha passes through; pixels with
// no weight around them are copied bit for bit.
ImageF smaaBlend(const ImageF& linear, const ImageF& weights);
// The three passes (or the edge view when s.debugEdges).
ImageF smaa(const ImageF& linear, const SmaaSettings& s, const ImageF* depth = nullptr);

}  // namespace moire::ref
