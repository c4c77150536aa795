#include "scene/Fidelity.h"

#include <algorithm>
#include <stdexcept>

namespace jetpick {
namespace {

struct Preset {
    const char* name;
    double depthsPerVoxel, spacingPerVoxel, spacingPerRadius, speedUp, couplingRate, bandDepths;
};

constexpr Preset kPresets[] = {
    {"coarse", 6.0, 3.0, 2.5, 300.0, 0.1, 2.0},
    {"fast", 8.0, 3.0, 3.0, 300.0, 0.1, 2.0},
    {"standard", 10.0, 5.0, 5.0, 300.0, 0.1, 3.0},
    {"fine", 16.0, 4.0, 8.0, 100.0, 0.3, 3.0},
};

} // namespace

const std::vector<std::string>& fidelityLevels() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> n;
        for (const Preset& p : kPresets) n.emplace_back(p.name);
        return n;
    }();
    return names;
}

void applyFidelity(SceneDesc& scene, const std::string& level) {
    const auto it = std::find_if(std::begin(kPresets), std::end(kPresets),
                                 [&](const Preset& p) { return level == p.name; });
    if (it == std::end(kPresets))
        throw std::invalid_argument("unknown fidelity '" + level + "' (coarse, fast, standard or fine)");
    const double voxel = scene.pick.depth / it->depthsPerVoxel;
    scene.rock.voxelSize = voxel;
    scene.water.particleSpacing =
        std::min(voxel / it->spacingPerVoxel, scene.jet.radius / it->spacingPerRadius);
    scene.pick.speedUp = it->speedUp;
    scene.jet.couplingRate = it->couplingRate;
    scene.rock.bandDepths = it->bandDepths;
}

} // namespace jetpick
