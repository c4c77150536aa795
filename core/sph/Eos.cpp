#include "sph/Eos.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace jetpick::sph {

namespace {

struct GruneisenTerms {
    double n, dn, d, dd; // numerator N(mu), denominator D(mu) and their mu-derivatives
};

GruneisenTerms gruneisenTerms(const WaterEos& e, double mu) {
    const double k = e.rho0 * e.c * e.c, m1 = mu + 1.0;
    GruneisenTerms t;
    t.n = k * mu * (1.0 + (1.0 - 0.5 * e.gamma0) * mu - 0.5 * e.a * mu * mu);
    t.dn = k * (1.0 + 2.0 * (1.0 - 0.5 * e.gamma0) * mu - 1.5 * e.a * mu * mu);
    t.d = 1.0 - (e.s1 - 1.0) * mu - e.s2 * mu * mu / m1 - e.s3 * mu * mu * mu / (m1 * m1);
    t.dd = -(e.s1 - 1.0) - e.s2 * mu * (mu + 2.0) / (m1 * m1) - e.s3 * mu * mu * (mu + 3.0) / (m1 * m1 * m1);
    return t;
}

} // namespace

double WaterEos::unclamped(double rho, double energy, double& c2) const {
    const double ratio = rho / rho0, mu = ratio - 1.0;
    if (kind == Kind::Tait) {
        const double powered = std::pow(ratio, taitGamma - 1.0);
        c2 = c * c * powered;
        return rho0 * c * c / taitGamma * (powered * ratio - 1.0);
    }
    // (dp/drho)_s = (dp/drho)_E + p/rho^2 (dp/de)_rho, with e = E/rho0 per unit mass.
    double p, dpdmu;
    if (mu <= 0.0) {
        p = rho0 * c * c * mu + (gamma0 + a * mu) * energy;
        dpdmu = rho0 * c * c + a * energy;
    } else {
        const GruneisenTerms t = gruneisenTerms(*this, mu);
        p = t.n / (t.d * t.d) + (gamma0 + a * mu) * energy;
        dpdmu = t.dn / (t.d * t.d) - 2.0 * t.n * t.dd / (t.d * t.d * t.d) + a * energy;
    }
    c2 = dpdmu / rho0 + p / (rho * rho) * rho0 * (gamma0 + a * mu);
    return p;
}

double WaterEos::pressureUnclamped(double rho, double energy) const {
    double c2;
    return unclamped(rho, energy, c2);
}

double WaterEos::pressure(double rho, double energy) const {
    return std::max(pressureUnclamped(rho, energy), cavitation);
}

double WaterEos::soundSpeed(double rho, double energy) const {
    double p, cs;
    state(rho, energy, p, cs);
    return cs;
}

void WaterEos::state(double rho, double energy, double& pOut, double& cOut) const {
    double c2;
    const double p = unclamped(rho, energy, c2);
    if (p <= cavitation) {
        pOut = cavitation;
        cOut = c;
        return;
    }
    pOut = p;
    cOut = c2 > 0.0 ? std::sqrt(c2) : c;
}

double WaterEos::densityAt(double p) const {
    p = std::max(p, cavitation);
    double rho = rho0 * (1.0 + p / (rho0 * c * c));
    for (int it = 0; it < 30; ++it) {
        double c2;
        const double pressure = unclamped(rho, 0.0, c2);
        const double step = (pressure - p) / std::max(c2, 0.01 * c * c);
        rho -= step;
        if (std::abs(step) < 1e-14 * rho) break;
    }
    return rho;
}

double WaterEos::shockSpeed(double up) const {
    if (up <= 0.0) return c;
    if (kind == Kind::Gruneisen) {
        // Us^3 - (C + S1 up) Us^2 - S2 up^2 Us - S3 up^3 = 0, Newton from the linear fit.
        double us = c + s1 * up;
        for (int it = 0; it < 50; ++it) {
            const double f = us * us * us - (c + s1 * up) * us * us - s2 * up * up * us - s3 * up * up * up;
            const double df = 3.0 * us * us - 2.0 * (c + s1 * up) * us - s2 * up * up;
            const double step = f / df;
            us -= step;
            if (std::abs(step) < 1e-14 * us) break;
        }
        return us;
    }
    // Tait: the compression mu behind the shock satisfies p(mu) mu = rho0 up^2 (1 + mu); bisection.
    double lo = 0.0, hi = 1.0;
    const auto g = [&](double mu) {
        return pressureUnclamped(rho0 * (1.0 + mu), 0.0) * mu - rho0 * up * up * (1.0 + mu);
    };
    for (int it = 0; it < 200; ++it) {
        const double mid = 0.5 * (lo + hi);
        (g(mid) > 0.0 ? hi : lo) = mid;
    }
    const double mu = 0.5 * (lo + hi);
    return up * (1.0 + mu) / mu;
}

} // namespace jetpick::sph
