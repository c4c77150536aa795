#pragma once
// The water particles: one structure of arrays, one std::vector per field (docs/theory.md §4).
//
// Every field is listed once in `fields()`, so that permute, erase and append touch all of them
// and a new field cannot be forgotten by one of them. All particles have the same mass (set by the
// fluid), so mass is not a field.
//
// Units: position m, velocity m/s, density kg/m^3, specific internal energy J/kg.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace jetpick::sph {

struct ParticleSet {
    std::vector<double> x, y, z;    ///< position, m
    std::vector<double> vx, vy, vz; ///< velocity, m/s
    std::vector<double> rho;        ///< density, kg/m^3
    std::vector<double> energy;     ///< specific internal energy, J/kg

    static constexpr size_t kFields = 8;
    std::array<std::vector<double>*, kFields> fields() { return {&x, &y, &z, &vx, &vy, &vz, &rho, &energy}; }
    std::array<const std::vector<double>*, kFields> fields() const {
        return {&x, &y, &z, &vx, &vy, &vz, &rho, &energy};
    }

    size_t size() const { return x.size(); }
    bool empty() const { return x.empty(); }

    /// Appends one particle.
    void append(double px, double py, double pz, double ux, double uy, double uz, double density, double e) {
        const std::array<double, kFields> v = {px, py, pz, ux, uy, uz, density, e};
        auto f = fields();
        for (size_t k = 0; k < kFields; ++k) f[k]->push_back(v[k]);
    }

    /// Reorders every field: particle k of the result is particle order[k] of the input. `scratch`
    /// is reused storage.
    void permute(const std::vector<uint32_t>& order, std::vector<double>& scratch) {
        scratch.resize(order.size());
        for (std::vector<double>* f : fields()) {
            const std::vector<double>& from = *f;
#pragma omp parallel for schedule(static)
            for (size_t k = 0; k < order.size(); ++k) scratch[k] = from[order[k]];
            f->swap(scratch);
        }
    }

    /// Removes the particles whose flag is non-zero, keeping the order of the others. Returns the
    /// number removed.
    size_t eraseFlagged(const std::vector<uint8_t>& remove) {
        size_t kept = 0;
        const size_t n = size();
        for (size_t i = 0; i < n; ++i) {
            if (remove[i]) continue;
            if (kept != i)
                for (std::vector<double>* f : fields()) (*f)[kept] = (*f)[i];
            ++kept;
        }
        for (std::vector<double>* f : fields()) f->resize(kept);
        return n - kept;
    }

    /// Removes the particles i for which flag(i) is true, keeping the order of the others: the one
    /// shape of every removal rule. `flags` is reused storage. Returns the number removed.
    template <class Flag>
    size_t eraseWhere(Flag flag, std::vector<uint8_t>& flags) {
        const size_t n = size();
        flags.assign(n, 0);
        size_t any = 0;
        for (size_t i = 0; i < n; ++i) {
            flags[i] = flag(i) ? 1 : 0;
            any += flags[i];
        }
        return any ? eraseFlagged(flags) : 0;
    }
};

} // namespace jetpick::sph
