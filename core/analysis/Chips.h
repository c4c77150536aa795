#pragma once
// Chips: the fragments a cut releases (rock/Fragments.h), as records and their statistics
// (docs/theory.md §6). Pure functions of the records.
//
// A chip's size is that of its cells' bounding box along the cut (length, x), across it (width, y)
// and down (thickness, z). The spacing of the chips is the mean travel between successive release
// events of chips at least `minVolume` large (smaller fragments are the crushed rock's fines and
// are counted, but do not make a chip event); releases less than `mergeTravel` apart are one event
// (one chip breaking in several pieces within a fraction of a cell of travel).
//
// Units: SI.

#include <cstddef>
#include <vector>

namespace jetpick {

struct ChipRecord {
    double travel = 0;                           ///< pick travel at the release, m
    size_t cells = 0;                            ///< cells released
    double volume = 0;                           ///< m^3
    double length = 0, width = 0, thickness = 0; ///< bounding box along x, y, z, m
    double mass = 0;                             ///< at the rock's physical density, kg
    double centre[3] = {0, 0, 0};                ///< centroid, m
    double energy = 0;                           ///< stored + kinetic energy it carried away, J
    bool intact = false;                         ///< it held intact rock (not only open cracks)
};

/// The sieve between chips and fines, in cutting depths: a fragment of at least (this d)^3 is a chip.
/// A size of the cut, not of the cells, so that what counts as a chip does not move with the voxel.
constexpr double kChipSieveDepths = 0.25;
/// Releases closer than this (in cutting depths) are one chip event.
constexpr double kChipEventDepths = 0.1;

struct ChipStatistics {
    size_t count = 0;                ///< chips of at least minVolume in the range
    size_t fragments = 0;            ///< every fragment released in the range (chips and fines)
    size_t events = 0;               ///< release events of chips
    double meanSpacing = 0;          ///< mean travel between successive events, m (0: fewer than 2)
    double meanVolume = 0;           ///< of the chips, m^3
    double largestVolume = 0;        ///< m^3
    double volume = 0;               ///< of every fragment, m^3
    double chipVolume = 0;           ///< of the chips, m^3
    double removedShare = 0;         ///< every fragment's volume over the removed volume, -
    std::vector<double> eventTravel; ///< travel of each chip event, m
};

/// Statistics of the records released at travel in [from, to], against `removedVolume` (m^3, every
/// cell the cut removed in that range, eroded or released).
ChipStatistics chipStatistics(const std::vector<ChipRecord>& chips, double from, double to, double minVolume,
                              double mergeTravel, double removedVolume);

} // namespace jetpick
