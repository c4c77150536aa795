#pragma once
// Equations of state of the water (docs/theory.md §4).
//
// Grueneisen, in the form of LS-DYNA's *EOS_GRUNEISEN, with mu = rho/rho0 - 1 and E the internal
// energy per unit initial volume:
//   compressed (mu > 0): p = rho0 C^2 mu [1 + (1 - g0/2) mu - (a/2) mu^2] / D^2 + (g0 + a mu) E,
//                        D = 1 - (S1 - 1) mu - S2 mu^2 / (mu + 1) - S3 mu^3 / (mu + 1)^2,
//   expanded (mu <= 0):  p = rho0 C^2 mu + (g0 + a mu) E.
// On the shock Hugoniot (E = p mu / (2 (1 + mu))) the compressed branch gives p = rho0 Us up with
// Us = C + S1 up + S2 up^2/Us + S3 up^3/Us^2: the fit the constants come from (`verify gruneisen`).
//
// Tait (Cole 1948; Monaghan 1994 for SPH): p = B ((rho/rho0)^gamma - 1), B = rho0 C^2 / gamma.
//
// Either is clamped from below at the cavitation pressure: water holds almost no tension.
//
// Units: rho in kg/m^3, E in J/m^3, p in Pa, speeds in m/s.

namespace jetpick::sph {

/// No defaults: the scene's are the only ones (waterEosFromScene(), convert/FromScene.h).
struct WaterEos {
    enum class Kind { Gruneisen, Tait };
    Kind kind = Kind::Gruneisen;
    double rho0 = 0, c = 0;                           ///< kg/m^3, m/s
    double s1 = 0, s2 = 0, s3 = 0, gamma0 = 0, a = 0; ///< -
    double taitGamma = 0;                             ///< -
    double cavitation = 0;                            ///< pressure floor, Pa

    /// Whether p depends on E, so that the particles must carry the energy equation.
    bool needsEnergy() const { return kind == Kind::Gruneisen && (gamma0 != 0.0 || a != 0.0); }

    /// The pressure before the cavitation floor, Pa.
    double pressureUnclamped(double rho, double energy) const;
    /// The pressure, at or above the cavitation floor, Pa.
    double pressure(double rho, double energy) const;
    /// Isentropic sound speed sqrt((dp/drho)_s), m/s; the reference C where the floor holds p or
    /// where the formula's slope is not positive.
    double soundSpeed(double rho, double energy) const;
    /// The density at which the pressure (at zero energy) is p, for p at or above the floor: the
    /// inverse of the EOS, by Newton's method, kg/m^3.
    double densityAt(double p) const;
    /// Pressure (at or above the floor) and sound speed together: what pressure() and soundSpeed()
    /// give, for one evaluation of the formula.
    void state(double rho, double energy, double& p, double& soundSpeed) const;
    /// Shock speed Us for a particle speed up >= 0 behind the shock, from the Hugoniot fit (the
    /// Grueneisen constants) or, for Tait, from its compressed state: m/s.
    double shockSpeed(double up) const;

  private:
    /// The pressure before the floor, and the square of the isentropic sound speed: the one place
    /// the formulas live.
    double unclamped(double rho, double energy, double& soundSpeed2) const;
};

} // namespace jetpick::sph
