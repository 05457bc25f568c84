#pragma once
// render.camera_path: the look-at camera of each frame of a sequence (moire render --frames N,
// the TAA study). Pure CPU.
#include "core/settings.hpp"

namespace moire {

// The camera of frame `frame` (0-based): s.camera unchanged when the path is none; otherwise a
// look-at camera (position, target; up, fov and the planes as s.camera gives them).
//  orbit: eye = center + (radius sin a, height, radius cos a), a = start + frame * step degrees,
//         looking at center;
//  dolly: eye = mix(from, to, frame / (frames - 1)) (held at `to` after the last), looking at
//         target.
CameraSettings cameraAtFrame(const RenderSettings& s, int frame);

// s with the camera of `frame` and frameIndex = frame.
RenderSettings settingsAtFrame(const RenderSettings& s, int frame);

}  // namespace moire
