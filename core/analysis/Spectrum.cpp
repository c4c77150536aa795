#include "analysis/Spectrum.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <fftw3.h>
#include <memory>
#include <stdexcept>
#include <string>

namespace jetpick {
namespace {

/// Linear interpolation of (x, y) at the uniform points x0 + k dx; x increasing.
std::vector<double> resample(const std::vector<double>& x, const std::vector<double>& y, double x0, double dx,
                             size_t n) {
    std::vector<double> out(n);
    size_t j = 0;
    for (size_t k = 0; k < n; ++k) {
        const double xk = x0 + double(k) * dx;
        while (j + 2 < x.size() && x[j + 1] < xk) ++j;
        const double span = x[j + 1] - x[j];
        const double t = span > 0 ? std::clamp((xk - x[j]) / span, 0.0, 1.0) : 0.0;
        out[k] = y[j] + t * (y[j + 1] - y[j]);
    }
    return out;
}

struct PlanDeleter {
    void operator()(fftw_plan_s* p) const { fftw_destroy_plan(p); }
};

} // namespace

double ForceSpectrum::bandPower(size_t c, double f0, double f1) const {
    double sum = 0;
    for (size_t k = 0; k + 1 < frequency.size(); ++k) {
        const double a = std::max(frequency[k], f0), b = std::min(frequency[k + 1], f1);
        if (b <= a) continue;
        // The trapezoid of [f_k, f_k+1], clipped to [a, b] (P linear in between).
        const double df = frequency[k + 1] - frequency[k];
        const auto at = [&](double f) {
            return psd[k][c] + (psd[k + 1][c] - psd[k][c]) * (f - frequency[k]) / df;
        };
        sum += 0.5 * (at(a) + at(b)) * (b - a);
    }
    return sum;
}

ForceSpectrum welchSpectrum(const std::vector<double>& travel,
                            const std::array<const std::vector<double>*, 3>& force, double from, double to,
                            const WelchSettings& settings) {
    for (const std::vector<double>* f : force)
        if (!f || f->size() != travel.size())
            throw std::invalid_argument("spectrum: each force needs one value per travel sample");
    if (!(to > from)) throw std::invalid_argument("spectrum: the travel range is empty");
    const auto first = std::lower_bound(travel.begin(), travel.end(), from);
    const auto last = std::upper_bound(travel.begin(), travel.end(), to);
    const size_t inRange = size_t(last - first);
    if (inRange < 16 || travel.size() < 2)
        throw std::invalid_argument("spectrum: " + std::to_string(inRange) +
                                    " samples in the travel range, at least 16 needed");
    ForceSpectrum s;
    s.samples = settings.samples ? settings.samples : std::min<size_t>(inRange, size_t(1) << 15);
    s.segment = settings.segment ? settings.segment : std::max<size_t>(8, s.samples / 4);
    if (s.samples < 16 || s.segment < 8 || s.segment > s.samples)
        throw std::invalid_argument("spectrum: a segment needs 8 to " + std::to_string(s.samples) +
                                    " samples");
    if (!(settings.overlap >= 0.0 && settings.overlap < 1.0))
        throw std::invalid_argument("spectrum: the overlap is a fraction in [0, 1)");
    const size_t overlapSamples = size_t(std::floor(settings.overlap * double(s.segment)));
    s.step = s.segment - overlapSamples;
    s.segments = (s.samples - s.segment) / s.step + 1;
    // The range actually covered by samples: from the first to the last sample inside [from, to].
    const double x0 = *first, x1 = *(last - 1);
    s.spacing = (x1 - x0) / double(s.samples - 1);
    const double fs = 1.0 / s.spacing;

    const size_t m = s.segment, bins = m / 2 + 1;
    std::vector<double> window(m);
    double sumW2 = 0;
    for (size_t i = 0; i < m; ++i) {
        window[i] = 0.5 - 0.5 * std::cos(2.0 * M_PI * double(i) / double(m)); // periodic Hann
        sumW2 += window[i] * window[i];
    }
    std::vector<double> in(m);
    std::vector<std::complex<double>> out(bins);
    const std::unique_ptr<fftw_plan_s, PlanDeleter> plan(
        fftw_plan_dft_r2c_1d(int(m), in.data(), reinterpret_cast<fftw_complex*>(out.data()), FFTW_ESTIMATE));
    if (!plan) throw std::runtime_error("spectrum: FFTW could not plan the transform");

    s.frequency.resize(bins);
    for (size_t k = 0; k < bins; ++k) s.frequency[k] = double(k) * fs / double(m);
    s.psd.assign(bins, {0.0, 0.0, 0.0});
    for (size_t c = 0; c < 3; ++c) {
        const std::vector<double> x = resample(travel, *force[c], x0, s.spacing, s.samples);
        double mean = 0;
        for (double v : x) mean += v;
        mean /= double(x.size());
        double var = 0;
        for (double v : x) var += (v - mean) * (v - mean);
        s.variance[c] = var / double(x.size());
        for (size_t g = 0; g < s.segments; ++g) {
            const double* seg = x.data() + g * s.step;
            double segMean = 0;
            for (size_t i = 0; i < m; ++i) segMean += seg[i];
            segMean /= double(m);
            for (size_t i = 0; i < m; ++i) in[i] = (seg[i] - segMean) * window[i];
            fftw_execute(plan.get());
            for (size_t k = 0; k < bins; ++k) {
                const bool edge = k == 0 || (m % 2 == 0 && k == bins - 1);
                s.psd[k][c] += (edge ? 1.0 : 2.0) * std::norm(out[k]) / (fs * sumW2);
            }
        }
        for (size_t k = 0; k < bins; ++k) s.psd[k][c] /= double(s.segments);
        size_t best = 1;
        for (size_t k = 1; k < bins; ++k)
            if (s.psd[k][c] > s.psd[best][c]) best = k;
        s.dominant[c] = bins > 1 ? s.frequency[best] : 0.0;
    }
    return s;
}

PowerShares powerShares(const ForceSpectrum& s, size_t c, double voxel, double depth) {
    PowerShares p;
    if (s.frequency.empty()) return p;
    const double top = s.frequency.back();
    const double total = s.bandPower(c, 0.0, top);
    if (!(total > 0)) return p;
    const double fCell = 1.0 / (2.0 * voxel), fLong = 2.0 / depth;
    p.cellScale = fCell < top ? s.bandPower(c, fCell, top) / total : 0.0;
    p.longWave = s.bandPower(c, 0.0, std::min(fLong, top)) / total;
    return p;
}

} // namespace jetpick
