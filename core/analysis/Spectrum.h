#pragma once
// Welch power spectral density of force histories against travel (docs/theory.md §6, `jetpick spectrum`).
//
// The signals are resampled uniformly in travel (linear interpolation at `samples` points over
// [from, to]), cut into segments of `segment` samples that overlap by `overlap`, each segment's mean
// removed and a periodic Hann window applied, and the segments' one-sided periodograms averaged:
// P(f) = 2 |X(f)|^2 / (fs sum w^2), fs = 1 / (sample spacing), not doubled at f = 0 and at the
// Nyquist frequency. That is scipy.signal.welch(x, fs, 'hann', nperseg, noverlap, detrend='constant',
// scaling='density'), and the integral of P over frequency is the signal's variance (Parseval, up to
// the window's averaging). Frequencies are spatial (1/m of travel); at a physical traverse speed v
// they are f v in Hz. FFTW computes the transforms.
//
// Units: travel in m, forces in N, PSD in N^2 m (per 1/m).

#include <array>
#include <cstddef>
#include <vector>

namespace jetpick {

struct WelchSettings {
    size_t samples = 0;   ///< uniform samples over [from, to]; 0: the input's count, at most 2^15
    size_t segment = 0;   ///< samples per segment; 0: a quarter of the samples (at least 8)
    double overlap = 0.5; ///< fraction of a segment shared with the next, in [0, 1)
};

struct ForceSpectrum {
    std::vector<double> frequency;          ///< 1/m, from 0 to the Nyquist frequency
    std::vector<std::array<double, 3>> psd; ///< per frequency: Fc, Fn, Fs, N^2 m
    std::array<double, 3> variance{};       ///< of each resampled signal, N^2
    std::array<double, 3> dominant{};       ///< frequency of the largest PSD above 0, 1/m
    double spacing = 0;                     ///< sample spacing, m
    size_t samples = 0, segment = 0, step = 0, segments = 0;
    /// Integral of the PSD of component c over [f0, f1] (trapezoids on the frequency grid), N^2.
    double bandPower(size_t c, double f0, double f1) const;
};

/// Who owns a force's fluctuation: the shares of the PSD's integral of component c at wavelengths
/// shorter than two cells (f > 1 / (2 h): the grid's) and longer than half the cutting depth
/// (f < 2 / d: the chips'), -.
struct PowerShares {
    double cellScale = 0, longWave = 0;
};
PowerShares powerShares(const ForceSpectrum& s, size_t c, double voxel, double depth);

/// The Welch PSD of three force components (fc, fn, fs, N) sampled at increasing travel (m), over
/// [from, to]. Throws std::invalid_argument when the range holds fewer than 16 samples or the
/// settings do not fit.
ForceSpectrum welchSpectrum(const std::vector<double>& travel,
                            const std::array<const std::vector<double>*, 3>& force, double from, double to,
                            const WelchSettings& settings = {});

} // namespace jetpick
