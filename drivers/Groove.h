#pragma once
// `jetpick groove RUN_DIR... [--out DIR]`: the mean groove cross-sections of several cut runs side
// by side (docs/interface.md): `grooves.csv` (run, width, depth, area, removed volume and how many separate
// grooves the mean cross-section has), `groove_profiles.csv` (every run's profile, long format) and,
// when matplotlib is present, `grooves.png` drawn by tools/plot_grooves.py.
//
// Separate grooves: maximal runs of cell columns whose mean removed depth is at least half a cell
// (the columns the groove's width counts), so a jet kerf beside the pick's groove with intact rock
// between them counts as a second groove, and one that merges with it does not.

#include <string>
#include <vector>

namespace jetpick::driver {

/// The number of separate grooves in a mean profile (z <= 0 at cell-column centres y, spacing h):
/// runs of columns with -z >= h / 2.
int countGrooves(const std::vector<double>& z, double h);

int grooveCommand(const std::vector<std::string>& runs, const std::string& out);

} // namespace jetpick::driver
