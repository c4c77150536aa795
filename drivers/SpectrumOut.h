#pragma once
// The files of a force spectrum (DESIGN §4): spectrum.csv in per-millimetre units and the
// spectrum.json record, shared by `jetpick run` and `jetpick spectrum`.

#include "RunCommon.h"
#include "analysis/Spectrum.h"

#include <fmt/core.h>
#include <string>

namespace jetpick::driver {

/// freq_per_mm, freq_Hz (at the physical traverse speed, m/s), and the one-sided PSD of Fc, Fn, Fs
/// in N^2 mm per 1/mm, so that its integral over freq_per_mm is the variance.
inline std::string spectrumCsv(const ForceSpectrum& s, double speed) {
    std::string out = "freq_per_mm,freq_Hz,psd_Fc_N2mm,psd_Fn_N2mm,psd_Fs_N2mm\n";
    for (size_t k = 0; k < s.frequency.size(); ++k)
        out += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", s.frequency[k] * 1e-3,
                           s.frequency[k] * speed, s.psd[k][0] * 1e3, s.psd[k][1] * 1e3, s.psd[k][2] * 1e3);
    return out;
}

/// The dominant frequencies, the power in the chip band [1 / (3 d), 1 / d] (cutting depth d, m;
/// none when d is 0) and the settings.
inline json spectrumJson(const ForceSpectrum& s, double speed, double depth, double from, double to) {
    json j = {{"dominant_freq_per_mm", s.dominant[0] * 1e-3},
              {"dominant_freq_Hz", s.dominant[0] * speed},
              {"dominant_freq_per_mm_Fn", s.dominant[1] * 1e-3},
              {"dominant_freq_per_mm_Fs", s.dominant[2] * 1e-3},
              {"variance_Fc_N2", s.variance[0]},
              {"integral_Fc_N2", s.bandPower(0, 0.0, s.frequency.back())}};
    if (depth > 0) {
        const double band = s.bandPower(0, 1.0 / (3.0 * depth), 1.0 / depth);
        j["chip_band_per_mm"] = {1e-3 / (3.0 * depth), 1e-3 / depth};
        j["chip_band_power_N2"] = band;
        j["chip_band_power_fraction"] = s.variance[0] > 0 ? band / s.variance[0] : 0.0;
    }
    j["settings"] = {{"from_mm", from * 1e3},
                     {"to_mm", to * 1e3},
                     {"samples", s.samples},
                     {"sample_mm", s.spacing * 1e3},
                     {"segment", s.segment},
                     {"segment_mm", double(s.segment) * s.spacing * 1e3},
                     {"overlap", s.segment > 0 ? double(s.segment - s.step) / double(s.segment) : 0.0},
                     {"noverlap", s.segment - s.step},
                     {"segments", s.segments},
                     {"window", "hann"},
                     {"detrend", "segment mean"},
                     {"speed_m_per_s", speed}};
    return j;
}

} // namespace jetpick::driver
