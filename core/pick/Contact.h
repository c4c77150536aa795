#pragma once
// Node-to-surface penalty contact of the rigid pick with the rock, with Coulomb friction
// (docs/theory.md §3).
//
// A rock node at x = X + u with signed distance phi < 0 from the pick surface gets
//   normal force  k (-phi) n                         (n the pick's outward normal),
//   friction      -min(mu k (-phi), m |v_t| / dt) v_t / |v_t|,
// with v_t the node's velocity relative to the pick, tangential to n. The cap m |v_t| / dt is the
// force that stops the relative sliding within one step: below it the node sticks. The forces go to
// the rock as NodeLoads; the force on the pick is minus their sum.
//
// Only candidate nodes are tested: those within `reach` of the surface when the list was built,
// found through the voxel index over the pick's box below the rock surface. The caller refreshes
// the list before the pick (or a node) can have moved by `reach`.
//
// Units: SI.

#include "pick/PickGeometry.h"
#include "rock/RockModel.h"

#include <vector>

namespace jetpick {

/// Penalty stiffness for the rock: scale * 0.1 * (lambda + 2 G) * h (about a tenth of the stiffness
/// a cell offers a corner node), N/m, and never stiffer than the carbide itself, pickModulus * h
/// (a carbide cube of one cell's edge; no cap when pickModulus is 0). At the study's rock and
/// carbide the cap bites from scale 166: "the pick's modulus taken at face value".
double contactStiffness(const RockModel& rock, double scale, double pickModulus = 0.0);

/// Factor (<= 1) that keeps the rock's time step stable with a penalty spring of stiffness k on a
/// node of one cell's share of mass: omega^2 = omega_rock^2 + k / m_node.
double contactTimeStepFactor(const RockModel& rock, double k);

class PickContact {
  public:
    PickContact(const PickGeometry& geometry, double stiffness, double friction);

    /// Rebuilds the candidate list for the pick at `tip`: live nodes in the pick's box below the
    /// height `surfaceZ + reach` whose distance from the surface is below `reach`.
    void refresh(const RockModel& rock, const Vec3& tip, double surfaceZ, double reach);

    /// Appends to rock.nodeLoads the contact forces for the pick at `tip` moving at `velocity`, from
    /// the rock's current displacements and velocities (one load per node in contact; the caller
    /// clears rock.nodeLoads once per rock step). Returns the force on the pick, N.
    Vec3 apply(RockModel& rock, const Vec3& tip, const Vec3& velocity);

    size_t candidates() const { return mCandidates.size(); }
    size_t inContact() const { return mInContact; }
    double stiffness() const { return mStiffness; }
    double deepestPenetration() const { return mDeepest; } ///< at the last apply(), m

  private:
    const PickGeometry& mGeometry;
    double mStiffness, mFriction;
    std::vector<uint32_t> mCandidates;
    size_t mInContact = 0;
    double mDeepest = 0;
};

} // namespace jetpick
