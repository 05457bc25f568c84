#!/usr/bin/env bash
# Rewrites the field table of docs/SCENE_FORMAT.md from the scene-file schema (src/io/scene_file
# sceneFormatMarkdownTable), through the test that otherwise checks the two are equal.
#   tools/update_scene_format.sh [build dir, default build/release]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build/release}"
cmake --build "$build" --target moire_io_tests >/dev/null
MOIRE_UPDATE_DOCS=1 "$build/tests/io/moire_io_tests" --gtest_filter=IoSceneFile.DocsContainGeneratedTable >/dev/null
"$build/tests/io/moire_io_tests" --gtest_filter=IoSceneFile.DocsContainGeneratedTable | tail -1
# The material block `special` has its own generated table.
MOIRE_UPDATE_DOCS=1 "$build/tests/io/moire_io_tests" --gtest_filter=IoSpecialBlock.DocsContainGeneratedTable >/dev/null
"$build/tests/io/moire_io_tests" --gtest_filter=IoSpecialBlock.DocsContainGeneratedTable | tail -1
