#pragma once
// The relations between a scene's keys that the per-key ranges of the parameter table cannot check:
// one owner for them, used by the scene reader (io/SceneFile.h, which adds the file and the line)
// and, for a cut, by the simulation itself (sim/Cut.h, checkCutScene()).

#include "scene/SceneDesc.h"

namespace jetpick {

/// Throws SceneError (scene/SceneError.h) naming the key when the scene cannot run: a specimen of
/// less than a cell or of more than 5e7 cells, a cut that checkCutScene() refuses, or cells too large
/// for the crack band (2 G_f / (sigma_t h) <= sigma_t / E: the softening would snap back).
void checkScene(const SceneDesc& scene);

} // namespace jetpick
