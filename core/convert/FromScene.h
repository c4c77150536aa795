#pragma once
// The converters from the scene (scene/SceneDesc.h, SI units) to each module's own parameters: the
// one room that reads both, so that the modules below read no scene and the scene reads no module.

#include "pick/PickGeometry.h"
#include "rock/RockModel.h"
#include "scene/SceneDesc.h"
#include "sph/Eos.h"
#include "sph/Fluid.h"

namespace jetpick {

/// The rock's constants in a scene (rock/Material.h), before the cell's edge enters.
RockConstants rockConstantsFromScene(const RockDesc& rock);

/// Material constants of the rock in a scene, for cell edge `voxelSize` (m). In a cut of depth `cutDepth`
/// (m; 0 outside a cut) a cracked cell erodes at a crack opening fixed by the depth:
/// rock.erosion_crack_strain at the reference edge rock.erosion_reference_depths * cutDepth, scaled to
/// the same opening on this edge (the strain as it is when either is 0).
RockMaterial rockMaterialFromScene(const RockDesc& rock, double voxelSize, double cutDepth = 0);

/// Dynamics settings of the rock in a scene (cell edge, mass scaling, hourglass, bulk viscosity,
/// safety).
RockDynamics rockDynamicsFromScene(const RockDesc& rock);

/// Pick shape of a scene.
PickShape pickShapeFromScene(const PickDesc& pick);

/// The water's equation of state; throws SceneError (water.eos) for an unknown name.
sph::WaterEos waterEosFromScene(const WaterDesc& water);

/// The fluid parameters of the scene's water.
sph::FluidParams fluidParamsFromScene(const WaterDesc& water);

} // namespace jetpick
