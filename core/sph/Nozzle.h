#pragma once
// The nozzle: a source of water particles at the jet's speed (docs/theory.md §4).
//
// The jet leaves the exit disc (centre `exit`, unit `axis`, radius R) at speed v along the axis,
// plus the velocity of the frame the nozzle is fixed to (the pick's). Upstream of the exit the
// nozzle holds `bufferLayers` layers of particles on a square lattice of the particle spacing,
// whose motion it prescribes (velocity, density rho0, no acceleration): the water that leaves the
// exit has full kernel support behind it and cannot flow back. A new layer enters the buffer
// whenever the last one has moved one layer spacing; that spacing is the particle spacing scaled
// so that the disc's lattice carries the mass flow of the true area pi R^2.
//
// Back pressure. A nozzle fed by a pump at pressure p cannot push water into a pocket at more
// than p: the speed follows Bernoulli, v = v0 sqrt(1 - p_b / p), with v0 the free jet's speed and
// p_b the back pressure on the exit, the water's push on the buffer along the axis over pi R^2
// (constrain() returns the push; throttle() takes p_b). A free jet has p_b near 0 and runs at v0;
// a jet pressed into the rock slows until the pocket's pressure stays below the pump's.
//
// Units: SI.

#include "sph/Fluid.h"

#include <array>
#include <cstddef>

namespace jetpick::sph {

struct NozzleDesc {
    std::array<double, 3> exit{};         ///< centre of the exit disc, m
    std::array<double, 3> axis{0, 0, -1}; ///< jet direction (normalised by the nozzle)
    double radius = 1e-3;                 ///< m
    double speed = 282.5;                 ///< free jet speed relative to the nozzle v0, m/s
    double pumpPressure = 40e6;           ///< p, for throttle(), Pa
    int bufferLayers = 3;                 ///< prescribed layers upstream of the exit
};

class Nozzle {
  public:
    /// Throws std::invalid_argument for a zero axis, radius or speed, or a radius below the spacing.
    Nozzle(const NozzleDesc& desc, double spacing);

    const NozzleDesc& desc() const { return mDesc; }
    /// The exit speed now (v0 until throttle() is called), m/s.
    double speed() const { return mSpeed; }
    /// Sets the exit speed for the back pressure p_b (Pa) on the exit: v0 sqrt(max(0, 1 - p_b / p)).
    void throttle(double backPressure);
    /// The back pressure that a push `force` (N) on the buffer makes, Pa.
    double backPressure(const std::array<double, 3>& force) const;
    /// Particles in one layer of the exit disc.
    size_t particlesPerLayer() const { return mDisc.size(); }
    /// Mass flow the jet carries, rho0 pi R^2 v (the layer spacing makes the lattice carry it), kg/s.
    double massFlow(double rho0) const;

    /// Fills the buffer at the start of a run.
    void prime(WcsphFluid& fluid);
    /// After computeRates(): prescribes the buffer particles (no acceleration, no density change).
    /// Returns the force the rest of the water and the walls exert on the buffer (N): what the
    /// nozzle takes to hold the jet's velocity against a back pressure.
    std::array<double, 3> constrain(WcsphFluid& fluid) const;
    /// After advance(dt): moves the nozzle with its frame (frame velocity u, m/s, over dt) and adds
    /// the layers the jet has made room for. Returns the particles added.
    size_t emit(WcsphFluid& fluid, double dt, const std::array<double, 3>& frameVelocity);

    /// Moves the nozzle by `by` (m) without time passing (its frame was carried along).
    void shift(const std::array<double, 3>& by) {
        for (size_t a = 0; a < 3; ++a) mDesc.exit[a] += by[a];
    }

    /// Whether a point is inside the buffer (upstream of the exit, within the radius plus half a
    /// spacing).
    bool inBuffer(double x, double y, double z) const;

  private:
    void addLayer(WcsphFluid& fluid, double upstream) const;
    /// The water's velocity in the buffer: the jet's plus the frame's, m/s.
    std::array<double, 3> jetVelocity() const;

    NozzleDesc mDesc;
    double mSpacing;
    double mLayerSpacing;                     ///< between layers along the axis, m
    std::array<double, 3> mU{}, mV{};         ///< unit vectors across the axis
    std::vector<std::array<double, 2>> mDisc; ///< lattice points of the exit disc, m
    std::array<double, 3> mFrameVelocity{};
    double mNewest = 0; ///< distance of the newest layer upstream of the exit, m
    double mSpeed = 0;  ///< exit speed now, m/s
};

} // namespace jetpick::sph
