#pragma once
// Fidelity presets (docs/theory.md §7): the resolution knobs of a cut, set from the cutting depth d and
// the jet radius R so that one name means the same accuracy at every depth.
//
//   level     voxel   water spacing          pick speed-up   coupling rate   band
//   coarse    d / 6   min(voxel / 3, R / 2.5)    300             0.1           2 d
//   fast      d / 8   min(voxel / 3, R / 3)      300             0.1           2 d
//   standard  d / 10  min(voxel / 5, R / 5)      300             0.1           3 d
//   fine      d / 16  min(voxel / 4, R / 8)      100             0.3           3 d
//
// `coarse` is the cheap bottom rung of `jetpick converge` ladders and a first look at a scene.
// The band is the half-width and depth of the rock around the cut that the solver keeps
// (`rock.band_depths`; its faces are viscous-spring boundaries).
// `standard` at d = 10 mm is the built-in default scene (1 mm voxels, 0.2 mm particles). The
// rock's mass is never scaled by a preset. What each level costs and how far it is from `fine`
// is what `jetpick converge` measures.
//
// Units: SI.

#include "scene/SceneDesc.h"

#include <string>
#include <vector>

namespace jetpick {

/// The names of the presets, coarsest first.
const std::vector<std::string>& fidelityLevels();

/// Sets the scene's resolution knobs from preset `level` for its depth and jet radius. Throws
/// std::invalid_argument for an unknown level.
void applyFidelity(SceneDesc& scene, const std::string& level);

} // namespace jetpick
