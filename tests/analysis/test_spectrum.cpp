// Welch spectra of force histories: Parseval, a pure sine, scipy.signal.welch, and `jetpick spectrum`.
#include "SummaryFile.h"
#include "analysis/Spectrum.h"
#include "support/TestSupport.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fmt/core.h>
#include <fstream>
#include <sys/wait.h>

using namespace jetpick;
namespace fs = std::filesystem;
using jetpick::test::shell;

namespace {

/// Deterministic noise in [-1, 1) (a 64-bit LCG), so the tests do not depend on a library's random
/// numbers.
struct Noise {
    uint64_t state = 12345;
    double operator()() {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return double(state >> 11) / double(uint64_t(1) << 52) - 1.0;
    }
};

} // namespace

TEST_CASE("Welch PSD: Parseval, a pure sine's peak and amplitude", "[spectrum]") {
    const size_t n = 8192;
    const double dx = 10e-6; // 10 micrometres of travel between samples
    std::vector<double> x(n), a(n), b(n), c(n);
    Noise noise;
    const double f0 = 64.0 / (2048 * dx); // exactly on a bin of 2048-sample segments: 3125 per m
    for (size_t i = 0; i < n; ++i) {
        x[i] = double(i) * dx;
        a[i] = 500.0 + 3.0 * std::sin(2.0 * M_PI * f0 * x[i]); // a sine of amplitude 3 N on a mean
        b[i] = 2.0 * noise();                                  // white noise, variance 4/3 N^2
        c[i] = 1.0 * std::sin(2.0 * M_PI * 1000.0 * x[i]) + 0.5 * noise();
    }
    WelchSettings ws;
    ws.segment = 2048;
    const ForceSpectrum s = welchSpectrum(x, {&a, &b, &c}, x.front(), x.back(), ws);
    CHECK(s.samples == n);
    CHECK(s.segments == 7); // (8192 - 2048) / 1024 + 1
    CHECK(s.spacing == Approx(dx));
    // The sine: its peak at f0, and the power around the peak is A^2 / 2 (the Hann window spreads
    // a bin-centred sine over three bins).
    CHECK(s.dominant[0] == Approx(f0).epsilon(1e-12));
    const double df = s.frequency[1] - s.frequency[0];
    CHECK(s.bandPower(0, f0 - 3 * df, f0 + 3 * df) == Approx(4.5).epsilon(1e-3));
    // Parseval: the integral of the PSD is the variance.
    for (size_t k = 0; k < 3; ++k) {
        const double integral = s.bandPower(k, 0.0, s.frequency.back());
        CHECK(integral == Approx(s.variance[k]).epsilon(0.03));
    }
    CHECK(s.variance[1] == Approx(4.0 / 3.0).epsilon(0.05));
    // The mean is removed: nothing at f = 0 from the 500 N.
    CHECK(s.psd[0][0] < 1e-6 * s.psd[64][0]);
    CHECK_THROWS_AS(welchSpectrum(x, {&a, &b, &c}, 0.0, 10 * dx), std::invalid_argument);
}

TEST_CASE("power shares: a cell-scale sawtooth and a chip-scale wave in known proportions", "[spectrum]") {
    // Two sines of amplitudes A1 at wavelength 1 mm (below two cells of 1.25 mm) and A2 at 20 mm
    // (beyond d/2 = 5 mm): their shares are A^2 / (A1^2 + A2^2), whatever the noise-free rest.
    const double h = 1.25e-3, d = 10e-3, dx = 20e-6;
    const size_t n = 16384;
    std::vector<double> x(n), a(n), z(n, 0.0);
    const double a1 = 3.0, a2 = 4.0;
    for (size_t i = 0; i < n; ++i) {
        x[i] = double(i) * dx;
        a[i] = 1000.0 + a1 * std::sin(2.0 * M_PI * x[i] / 1e-3) + a2 * std::sin(2.0 * M_PI * x[i] / 20e-3);
    }
    WelchSettings ws;
    ws.segment = 8192;
    const ForceSpectrum s = welchSpectrum(x, {&a, &z, &z}, x.front(), x.back(), ws);
    const PowerShares p = powerShares(s, 0, h, d);
    CHECK(p.cellScale == Approx(9.0 / 25.0).epsilon(0.03));
    CHECK(p.longWave == Approx(16.0 / 25.0).epsilon(0.03));
    // The summary's spectrum block carries them, with the dominant wavelength (the 20 mm wave).
    const json j = spectrumJson(s, 2.0 / 60.0, d, x.front(), x.back(), h);
    CHECK(j["cell_scale_power_fraction"].get<double>() == Approx(p.cellScale));
    CHECK(j["long_wave_power_fraction"].get<double>() == Approx(p.longWave));
    CHECK(j["dominant_wavelength_mm"].get<double>() == Approx(1e3 / s.dominant[0]));
    CHECK(!spectrumJson(s, 2.0 / 60.0, d, x.front(), x.back()).contains("cell_scale_power_fraction"));
    // A flat signal has no shares.
    const PowerShares none = powerShares(welchSpectrum(x, {&z, &z, &z}, x.front(), x.back(), ws), 0, h, d);
    CHECK(none.cellScale == 0.0);
    CHECK(none.longWave == 0.0);
}

TEST_CASE("jetpick spectrum matches scipy.signal.welch with the same settings", "[spectrum][cli]") {
    const fs::path dir = jetpick::test::tempDir("spectrum");
    {
        std::ofstream f(dir / "force.csv");
        f << "travel_mm,time_s,Fc_N,Fn_N,Fs_N\n";
        Noise noise;
        for (int i = 0; i < 4096; ++i) {
            const double t = i * 0.01; // mm
            f << fmt::format("{:.2f},{},{:.9g},{:.9g},{:.9g}\n", t, i * 1e-6,
                             400 + 150 * std::sin(2 * M_PI * 0.33 * t) + 50 * noise(),
                             200 + 80 * std::sin(2 * M_PI * 0.9 * t) + 20 * noise(), 30 * noise());
        }
    }
    REQUIRE(shell(std::string(JETPICK_BINARY) + " spectrum " + (dir / "force.csv").string() + " --out " +
                  (dir / "out").string() + " --segment-mm 10.24 --depth-mm 10 > /dev/null") == 0);
    // scipy on the same samples: 1024-sample segments, half overlap, Hann, segment means removed.
    const std::string script = R"PY(
import sys, json, numpy as np
from scipy.signal import welch
d = np.genfromtxt(sys.argv[1] + "/force.csv", delimiter=",", names=True)
s = np.genfromtxt(sys.argv[2] + "/spectrum.csv", delimiter=",", names=True)
meta = json.load(open(sys.argv[2] + "/spectrum.json"))["settings"]
assert meta["segment"] == 1024 and meta["noverlap"] == 512, meta
for col in ("Fc", "Fn", "Fs"):
    f, p = welch(d[col + "_N"], fs=1.0 / 0.01, window="hann", nperseg=1024, noverlap=512,
                 detrend="constant", scaling="density")
    assert np.allclose(s["freq_per_mm"], f, rtol=1e-8, atol=1e-12), col
    ours = s["psd_" + col + "_N2mm"]
    assert np.allclose(ours, p, rtol=1e-6, atol=1e-9 * p.max()), (col, np.abs(ours - p).max() / p.max())
print("scipy agrees")
)PY";
    std::ofstream(dir / "check.py") << script;
    CHECK(shell("/usr/bin/python3 " + (dir / "check.py").string() + " " + dir.string() + " " +
                (dir / "out").string()) == 0);

    // Bad input: exit code 2, naming the file.
    std::ofstream(dir / "bad.csv") << "travel_mm,Fc_N,Fn_N,Fs_N\n0,1,2,3\n0.1,x,2,3\n";
    CHECK(shell(std::string(JETPICK_BINARY) + " spectrum " + (dir / "bad.csv").string() + " 2> /dev/null") ==
          2);
    std::ofstream(dir / "nofc.csv") << "travel_mm,Fn_N,Fs_N\n0,2,3\n";
    CHECK(shell(std::string(JETPICK_BINARY) + " spectrum " + (dir / "nofc.csv").string() + " 2> /dev/null") ==
          2);
    fs::remove_all(dir);
}
