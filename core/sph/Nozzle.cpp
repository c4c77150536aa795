#include "sph/Nozzle.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace jetpick::sph {

Nozzle::Nozzle(const NozzleDesc& desc, double spacing) : mDesc(desc), mSpacing(spacing), mSpeed(desc.speed) {
    auto& a = mDesc.axis;
    const double len = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    if (!(len > 0.0)) throw std::invalid_argument("nozzle: the jet axis is zero");
    if (!(desc.speed > 0.0)) throw std::invalid_argument("nozzle: the jet speed must be positive");
    if (!(desc.radius >= spacing))
        throw std::invalid_argument("nozzle: the jet radius is below the particle spacing");
    for (double& c : a) c /= len;
    // Two unit vectors across the axis.
    const std::array<double, 3> helper =
        std::abs(a[2]) < 0.9 ? std::array<double, 3>{0, 0, 1} : std::array<double, 3>{1, 0, 0};
    mU = {a[1] * helper[2] - a[2] * helper[1], a[2] * helper[0] - a[0] * helper[2],
          a[0] * helper[1] - a[1] * helper[0]};
    const double ul = std::sqrt(mU[0] * mU[0] + mU[1] * mU[1] + mU[2] * mU[2]);
    for (double& c : mU) c /= ul;
    mV = {a[1] * mU[2] - a[2] * mU[1], a[2] * mU[0] - a[0] * mU[2], a[0] * mU[1] - a[1] * mU[0]};
    // Square lattice points, centred on the axis, within the radius.
    const int m = int(std::ceil(desc.radius / spacing));
    for (int i = -m; i <= m; ++i)
        for (int j = -m; j <= m; ++j) {
            const double u = (i + 0.5) * spacing, v = (j + 0.5) * spacing;
            if (u * u + v * v <= desc.radius * desc.radius) mDisc.push_back({u, v});
        }
    // Layers a little closer or farther than the spacing, so that the jet carries the mass flow of
    // its true area, rho0 pi R^2 v, with particles of mass rho0 dx^3.
    mLayerSpacing = double(mDisc.size()) * spacing * spacing * spacing / (M_PI * desc.radius * desc.radius);
}

double Nozzle::massFlow(double rho0) const {
    return rho0 * double(mDisc.size()) * mSpacing * mSpacing * mSpacing / mLayerSpacing * mSpeed;
}

void Nozzle::throttle(double backPressure) {
    mSpeed = mDesc.speed * std::sqrt(std::max(0.0, 1.0 - backPressure / mDesc.pumpPressure));
}

double Nozzle::backPressure(const std::array<double, 3>& force) const {
    const auto& a = mDesc.axis;
    return -(force[0] * a[0] + force[1] * a[1] + force[2] * a[2]) / (M_PI * mDesc.radius * mDesc.radius);
}

std::array<double, 3> Nozzle::jetVelocity() const {
    const auto& a = mDesc.axis;
    return {mSpeed * a[0] + mFrameVelocity[0], mSpeed * a[1] + mFrameVelocity[1],
            mSpeed * a[2] + mFrameVelocity[2]};
}

void Nozzle::addLayer(WcsphFluid& fluid, double upstream) const {
    const auto& e = mDesc.exit;
    const auto& a = mDesc.axis;
    const double rho0 = fluid.params().eos.rho0;
    const std::array<double, 3> v = jetVelocity();
    for (const auto& d : mDisc)
        fluid.particles().append(e[0] - upstream * a[0] + d[0] * mU[0] + d[1] * mV[0],
                                 e[1] - upstream * a[1] + d[0] * mU[1] + d[1] * mV[1],
                                 e[2] - upstream * a[2] + d[0] * mU[2] + d[1] * mV[2], v[0], v[1], v[2], rho0,
                                 0.0);
}

void Nozzle::prime(WcsphFluid& fluid) {
    // Layers at 0.5, 1.5, ... spacings upstream of the exit.
    for (int l = 0; l < mDesc.bufferLayers; ++l) addLayer(fluid, (l + 0.5) * mLayerSpacing);
    mNewest = (mDesc.bufferLayers - 0.5) * mLayerSpacing;
}

bool Nozzle::inBuffer(double x, double y, double z) const {
    const auto& e = mDesc.exit;
    const auto& a = mDesc.axis;
    const double rx = x - e[0], ry = y - e[1], rz = z - e[2];
    const double along = rx * a[0] + ry * a[1] + rz * a[2];
    if (along >= 0.0 || along < -(mDesc.bufferLayers + 1) * mLayerSpacing) return false;
    const double cx = rx - along * a[0], cy = ry - along * a[1], cz = rz - along * a[2];
    const double reach = mDesc.radius + 0.5 * mSpacing;
    return cx * cx + cy * cy + cz * cz <= reach * reach;
}

std::array<double, 3> Nozzle::constrain(WcsphFluid& fluid) const {
    const ParticleSet& p = fluid.particles();
    const double rho0 = fluid.params().eos.rho0, m = fluid.mass();
    const std::array<double, 3> v = jetVelocity();
    std::array<double, 3> force{0.0, 0.0, 0.0};
    for (size_t i = 0; i < p.size(); ++i)
        if (inBuffer(p.x[i], p.y[i], p.z[i])) {
            // What the water and the walls push on the held particle (the buffer's own pairs cancel).
            force[0] += m * fluid.accelerationX()[i];
            force[1] += m * fluid.accelerationY()[i];
            force[2] += m * fluid.accelerationZ()[i];
            fluid.prescribe(i, v, rho0);
        }
    return force;
}

size_t Nozzle::emit(WcsphFluid& fluid, double dt, const std::array<double, 3>& frameVelocity) {
    for (size_t a = 0; a < 3; ++a) mDesc.exit[a] += frameVelocity[a] * dt;
    mFrameVelocity = frameVelocity;
    // The layers moved v dt along the axis relative to the nozzle.
    mNewest -= mSpeed * dt;
    size_t added = 0;
    while (mNewest < (mDesc.bufferLayers - 1.5) * mLayerSpacing) {
        mNewest += mLayerSpacing;
        addLayer(fluid, mNewest);
        added += mDisc.size();
    }
    return added;
}

} // namespace jetpick::sph
