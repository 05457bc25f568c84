#pragma once
// `moire taa-quality [SCENE...] [--frames N] [--truth-samples K] [--size WxH] [--json]
// [--images DIR]`: the study of docs/techniques/taa.md, on the GPU path against the CPU
// reference's supersampled ground truth (ref renderAaGroundTruth).
//  static camera: TAA's error after 1, 2, 4, ... N frames of its jitter sequence, beside no AA,
//    MSAA 4x, FSAA 2x and SMAA (one frame each), with each one's cost per frame;
//  moving camera (scenes with render.camera_path): every frame against its own ground truth
//    (ghosting and blur show as error), and the sharpness of the last frame: FLIP, and the
//    gradient energy of the image over that of the truth (1: as sharp, below 1: blurred).
#include <CLI/CLI.hpp>

namespace moire {

CLI::App* addTaaQualityCommand(CLI::App& app);
int runTaaQualityCommand();

}  // namespace moire
