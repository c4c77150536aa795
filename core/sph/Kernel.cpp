#include "sph/Kernel.h"

#include <stdexcept>

namespace jetpick::sph {

KernelKind kernelKindFromName(const std::string& name) {
    if (name == "wendland") return KernelKind::WendlandC2;
    if (name == "cubic") return KernelKind::CubicSpline;
    throw std::invalid_argument("water.kernel: unknown kernel '" + name + "' (wendland, cubic)");
}

Kernel::Kernel(KernelKind k, double smoothingLength) : kind(k), h(smoothingLength) {
    if (!(h > 0.0)) throw std::invalid_argument("kernel: the smoothing length must be positive");
    const double pi = 3.14159265358979323846, h3 = h * h * h;
    norm = k == KernelKind::WendlandC2 ? 21.0 / (16.0 * pi * h3) : 1.0 / (pi * h3);
    invH2 = 1.0 / (h * h);
    support2 = 4.0 * h * h;
    gradScale = (k == KernelKind::WendlandC2 ? -5.0 * norm : norm) * invH2;
}

} // namespace jetpick::sph
