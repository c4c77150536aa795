#pragma once
// Fragments: live rock that open cracks and removed cells have cut off from the anchored rock, and
// their release as chips (docs/theory.md §2.4).
//
// A cell's crack is open when its tensile damage reaches the erosion damage (rock.erosion_damage):
// it carries no tension and across its plane only friction (rock/Material.h). What stays:
//   - the anchored intact rock: the components of intact cells (face-linked) one of whose nodes the
//     boundary holds (a spring or dashpot of the band's faces, or a fixed node): the bulk;
//   - the clusters of open cells (face-linked) that touch the bulk or that the boundary holds: the
//     cracks on the bulk's side, which carry compression and erode as before.
// Every other live cell moves: intact blocks cut off by open cracks or removed cells, with the open
// clusters they touch. The moving cells, face-linked, are the fragments; each leaves in one piece
// as a chip. (A chip whose cracks are smeared over all its cells is an open cluster on the bulk: it
// stays. Releasing such rubble beyond the crack's skin on the bulk was measured and found too eager:
// docs/decisions/fragments-as-chips.md.)
//
// The search is three passes of a union-find over the cells' face links (the +x, +y, +z neighbours from
// the topology's node-cell table), O(cells), no OpenVDB lookup.

#include "rock/RockModel.h"

#include <cstdint>
#include <vector>

namespace jetpick {

/// A group of live cells cut off from the anchored rock (flat cell indices, ascending).
struct Fragment {
    std::vector<uint32_t> cells;
    bool intact = false; ///< it holds at least one intact cell (not only open cracks)
};

/// True when cell e's crack is open (tensile damage at rock.erosion_damage).
inline bool crackOpen(const RockModel& m, size_t e) {
    return m.crackStrain[e] >= m.material.erosionDamage * m.material.crackStrainFull;
}

/// The fragments of `rock` now, in ascending order of their first cell.
std::vector<Fragment> findFragments(const RockModel& rock);

/// What a released fragment carried, for the records and the energy books.
struct Release {
    size_t cells = 0;
    double stored = 0;  ///< elastic + hourglass energy, J
    double kinetic = 0; ///< kinetic energy of its nodes' share of mass, J
};

/// Removes the cells of `fragment` from the rock between two steps (status Chipped), as erosion
/// does: their stress and hourglass forces go, their nodes lose the cells' mass (a node left with
/// no cell is removed) and carry their velocity on. Their stored and kinetic energy goes to
/// energy.chips. The half step of stress work the node forces have not yet seen of these cells
/// stays in the work ahead until the next step recomputes it (one step's work of a few cells).
Release releaseFragment(RockModel& rock, const Fragment& fragment);

} // namespace jetpick
