#pragma once
// A laboratory specimen test on the voxel rock: a prism loaded along x by a displacement-controlled
// platen, the rock-only scene type ("specimen").
//
// Boundary conditions: frictionless platens (only u_x prescribed on the end faces: fixed at x = 0,
// moving at x = L), and symmetry planes y = 0 (u_y = 0) and z = 0 (u_z = 0) that remove the rigid
// modes without restraining the Poisson expansion, so the stress is uniaxial and uniform until
// the rock fails. The platen speed ramps up over ten P-wave transit times.
//
// In tension the cells outside the mid-length layer are made `strongerOutside` times stronger, so
// the crack forms in that layer at the nominal strength.
//
// The caller owns the loop: while (!test.done()) test.step();

#include "rock/RockModel.h"
#include "scene/SceneDesc.h"

#include <memory>
#include <vector>

namespace jetpick {

struct SpecimenSample {
    double time;   ///< s
    double strain; ///< nominal axial strain (platen displacement / length), tension positive
    double stress; ///< platen force / cross-section, tension positive, Pa
};

class SpecimenTest {
  public:
    SpecimenTest(const SpecimenDesc& specimen, const RockDesc& rock);

    void step();
    bool done() const;
    /// Fraction of the planned test completed, in [0, 1].
    double progress() const;

    const RockModel& rock() const { return *mRock; }
    RockModel& rock() { return *mRock; }
    bool tension() const { return mTension; }

    double strain() const;                        ///< current nominal axial strain, tension positive
    double stress() const;                        ///< current platen stress, tension positive, Pa
    double crossSection() const { return mArea; } ///< m^2
    double length() const { return mLength; }     ///< m
    /// Largest |stress| seen, Pa, and the strain it was seen at.
    double peakStress() const { return mPeak; }
    double strainAtPeak() const { return mStrainAtPeak; }
    /// Plastic and crack dissipation per unit cross-section, J/m^2.
    double dissipatedPerArea() const { return mRock->energy.plasticCrack / mArea; }
    /// Number of steps the test is planned to take.
    size_t plannedSteps() const { return mPlannedSteps; }

  private:
    std::unique_ptr<RockModel> mRock;
    bool mTension = false;
    double mLength = 0, mArea = 0, mFinalStrain = 0;
    double mPeak = 0, mStrainAtPeak = 0;
    size_t mPlannedSteps = 0;
    std::vector<uint32_t> mPlatenNodes;
};

} // namespace jetpick
