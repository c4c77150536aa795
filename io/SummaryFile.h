#pragma once
// summary.json: the run record (sim/RunSummary.h) in the file's units, for every scene type, and
// the spectrum files (spectrum.csv, spectrum.json) that `jetpick run` and `jetpick spectrum`
// share. The one place where a run's figures are converted to the units their keys name.

#include "analysis/Spectrum.h"
#include "sim/RunSummary.h"

#include <nlohmann/json.hpp>
#include <string>

namespace jetpick {

using json = nlohmann::ordered_json;

/// The energy books: external work, internal, kinetic, dissipated, eroded, frozen, the springs' and
/// the balance error, J.
json energyJson(const EnergyAccount& energy);

/// The summary as summary.json holds it; `version` is the build's record (git hash, dirty flag,
/// build type).
json summaryJson(const RunSummary& summary, const json& version);

/// Writes summaryJson() to `path` atomically (io/Output.h). Throws IoError.
void writeSummary(const std::string& path, const RunSummary& summary, const json& version);

/// spectrum.csv: freq_per_mm, freq_Hz (at the physical traverse speed, m/s), and the one-sided PSD
/// of Fc, Fn, Fs in N^2 mm per 1/mm, so that its integral over freq_per_mm is the variance.
std::string spectrumCsv(const ForceSpectrum& s, double speed);

/// The dominant frequencies, the power in the chip band [1 / (3 d), 1 / d] (cutting depth d, m;
/// none when d is 0) and the settings, over the travel [from, to] (m). With the cell edge h (m,
/// not 0): the shares of Fc's spectrum at wavelengths shorter than two cells and longer than d / 2
/// (cellPowerFraction(), analysis/Spectrum.h).
json spectrumJson(const ForceSpectrum& s, double speed, double depth, double from, double to,
                  double voxel = 0.0);

} // namespace jetpick
