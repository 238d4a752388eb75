// The PIM corrections (Chiu & Weng 2019, as named by Weng et al.). The papers name them
// without their algorithms; each is designed here from its purpose, acts on the contacts
// of one side of one bolt sorted along the interface, and can be switched off alone.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include "pim/contact_law.hpp"

namespace pim {

// The per-step view of one contact that the corrections work on.
struct SideContact {
    ContactForce* force = nullptr;
    double arc_length = 0.0;       // s along the interface (m)
    double footprint_half = 0.0;   // half-length of the particle's shadow on the interface (m)
    double area = 0.0;             // this step's area (m^2)
    double previous_area = 0.0;    // last step's area (m^2), 0 for a new contact
    Vec3 normal;                   // unit normal of the interface at the contact, rock side
    bool is_new = false;
};

// 1. Contact area equalization.
// Error corrected: with the smooth-joint's per-contact area pi*min(R1,R2)^2 the areas of
// the contacts on an interface sum to anything but the interface's area (more small
// particles touch it than large ones), so its stiffness and cohesion scale with particle
// size. Here the interface is shared out along the bolt: each contact owns the stretch
// closer to it than to its neighbours (the boundary is the midpoint of their positions,
// held between the two shadows [s - h, s + h] where they overlap or leave a gap). A gap
// up to the two shadows' lengths together (about two particle diameters: a particle of the
// row sitting a little higher) is the roughness of a packing, not an opening, and is
// shared too; across a wider gap, and at the ends of a row, a contact owns no more than
// its shadow. The areas then sum to the length of interface in contact
// with the rock, times the slab thickness, for any particle size and arrangement.
inline void equalize_areas(std::vector<SideContact>& side, double interface_length,
                           double slab_thickness) {
    const std::size_t n = side.size();
    auto lo_of = [&](std::size_t k) {
        return std::max(0.0, side[k].arc_length - side[k].footprint_half);
    };
    auto hi_of = [&](std::size_t k) {
        return std::min(interface_length, side[k].arc_length + side[k].footprint_half);
    };
    double left = n ? lo_of(0) : 0.0;  // start of contact k's cell
    for (std::size_t k = 0; k < n; ++k) {
        double right = hi_of(k), next_left = 0.0;
        if (k + 1 < n) {
            const double next_lo = lo_of(k + 1);
            const double gap = next_lo - right;
            if (gap <= 2.0 * (side[k].footprint_half + side[k + 1].footprint_half)) {
                const double mid = 0.5 * (side[k].arc_length + side[k + 1].arc_length);
                const double a = std::min(right, next_lo), b = std::max(right, next_lo);
                right = std::max(left, std::min(std::max(mid, a), b));
                next_left = right;
            } else {
                next_left = next_lo;
            }
        }
        side[k].area = std::max(0.0, right - left) * slab_thickness;
        left = std::max(next_left, right);
    }
}

// 2. Normal and shear stiffness adjustment (part 1 of 2; part 2 is in interface_system.hpp).
// Error corrected: areas change as particles move along the interface and neighbours come
// and go, but an incremental force keeps the area of the step it was built in; a contact's
// stiffness (force over displacement) would then depend on its area history. Rescaling the
// stored elastic force by area_now / area_before keeps every contact at k * A_now * u.
inline void adjust_stiffness(std::vector<SideContact>& side, bool normal, bool shear) {
    for (auto& c : side) {
        if (c.is_new || c.previous_area <= 0.0 || c.area == c.previous_area) continue;
        const double ratio = c.area / c.previous_area;
        if (normal) c.force->normal_force *= ratio;
        if (shear) c.force->shear_force = ratio * c.force->shear_force;
    }
}

// Index of the nearest contact to position s in direction dir (-1 or +1) that passes keep.
template <class Keep>
inline long nearest(const std::vector<SideContact>& side, long from, int dir, Keep keep) {
    for (long j = from; j >= 0 && j < static_cast<long>(side.size()); j += dir)
        if (keep(side[j])) return j;
    return -1;
}

// Add a shear force to contact j up to its Coulomb limit; returns what did not fit.
inline Vec3 add_shear_up_to_limit(SideContact& c, Vec3 extra, const InterfaceParameters& p) {
    c.force->shear_force += in_plane(extra, c.normal);
    return cap_shear(*c.force, p, c.area);   // a brittle bond pushed past its limit breaks
}

// Hand a shear force to the sticking contacts nearest to slot `from` in direction dir,
// each taking what fits under its limit; returns what no contact could take.
inline Vec3 pass_shear_along(std::vector<SideContact>& side, long from, int dir, Vec3 amount,
                             const InterfaceParameters& p) {
    for (long j = from; j >= 0 && j < static_cast<long>(side.size()) && norm(amount) > 0.0;
         j += dir) {
        SideContact& c = side[j];
        if (c.is_new || c.force->slipping || shear_strength(p, *c.force, c.area) <= 0.0) continue;
        amount = add_shear_up_to_limit(c, amount, p);
    }
    return amount;
}

// 3. Surplus (exceeded) force recapture.
// Error corrected: particle arrangement makes some contacts reach their Coulomb limit, or
// leave the interface, while their neighbours still stick; the incremental law drops the
// excess, so the interface softens and loses strength before it has slipped as a whole.
// The surplus of a slipping or ended contact is handed half to the nearest sticking
// contact on each side along the bolt (then to the next, when one saturates); only force
// that no contact on this side can take is lost, i.e. once the whole side slips.
// `surplus[k]` is contact k's surplus; ended contacts enter as (arc_length, force) pairs.
struct EndedContact {
    double arc_length = 0.0;
    double normal_force = 0.0;
    Vec3 shear_force;
};

inline long slot_at(const std::vector<SideContact>& side, double s) {
    return static_cast<long>(std::lower_bound(side.begin(), side.end(), s,
                                              [](const SideContact& c, double v) {
                                                  return c.arc_length < v;
                                              }) -
                             side.begin());
}

inline void recapture_surplus(std::vector<SideContact>& side, const std::vector<Vec3>& surplus,
                              const std::vector<EndedContact>& ended,
                              const InterfaceParameters& p) {
    auto spread = [&](long left_from, long right_from, Vec3 amount) {
        Vec3 rest = pass_shear_along(side, left_from, -1, 0.5 * amount, p);
        rest = pass_shear_along(side, right_from, +1, 0.5 * amount + rest, p);
        pass_shear_along(side, left_from, -1, rest, p);  // what the right could not take
    };
    for (std::size_t k = 0; k < side.size(); ++k)
        if (norm(surplus[k]) > 0.0) spread(static_cast<long>(k) - 1, static_cast<long>(k) + 1,
                                           surplus[k]);
    for (const auto& e : ended) {
        const long slot = slot_at(side, e.arc_length);
        spread(slot - 1, slot, e.shear_force);
    }
}

// Mean stress (force over area) of the nearest established contacts either side of slot k.
struct NeighbourPair {
    long left = -1, right = -1;
};
inline NeighbourPair established_neighbours(const std::vector<SideContact>& side, long left_from,
                                            long right_from) {
    auto established = [](const SideContact& c) { return !c.is_new && c.area > 0.0; };
    return {nearest(side, left_from, -1, established), nearest(side, right_from, +1, established)};
}

// 4. Shear force compensation: the paper's fourth correction is not one here. Its error is
// a contact that restarts at zero shear force while its particle is still loaded. In PFC a
// contact is a ball-ball pair, so a rock particle sliding along the bolt ends its contact
// with one bolt ball and starts a new one, at zero shear force, with the next. Here a
// contact is a rock particle against the whole bolt face (interface_system.hpp keys it by
// bolt and particle), so a particle keeps its contact, and its force, along the bolt; the
// force of a contact that does end goes to its neighbours (3, surplus force recapture). A
// particle that truly arrives adds a contact at zero force and leaves the face's total
// unchanged. Measured while it was a switch (commit c616fc4: results/lab/
// correction_ablation.csv and the interface ablation there): no effect above the time-step
// noise in any of 5 cases, none at all in the pull-out (no contact arrives while the
// interface is loaded), +0.44% on the direct shear's peak against a noise of 0.77%.
// 5. Normal force redistribution.
// Error corrected: a new contact carries no normal force while its neighbours carry its
// share of the normal load, so normal stress, and with it frictional strength, is uneven
// along the interface; a contact that ends drops its normal load onto nobody. A new
// contact takes its area's share of the normal force of its two nearest established
// neighbours, A_new / (A_new + A_neighbours), and they keep the rest, each scaled alike;
// the normal force of an ended contact goes to its two nearest neighbours by area.
inline void share_normal_with_new_contacts(std::vector<SideContact>& side) {
    for (std::size_t k = 0; k < side.size(); ++k) {
        SideContact& c = side[k];
        if (!c.is_new || c.area <= 0.0) continue;
        const NeighbourPair nb =
            established_neighbours(side, static_cast<long>(k) - 1, static_cast<long>(k) + 1);
        double donor_area = 0.0, donor_normal = 0.0;
        for (long d : {nb.left, nb.right}) {
            if (d < 0) continue;
            donor_area += side[d].area;
            donor_normal += side[d].force->normal_force;
        }
        if (donor_area <= 0.0 || donor_normal <= 0.0) continue;
        const double share = c.area / (c.area + donor_area);
        c.force->normal_force += share * donor_normal;
        c.force->gap = 0.0;
        for (long d : {nb.left, nb.right})
            if (d >= 0) side[d].force->normal_force *= 1.0 - share;
    }
}

inline void redistribute_ended_normal_forces(std::vector<SideContact>& side,
                                             const std::vector<EndedContact>& ended) {
    for (const auto& e : ended) {
        if (e.normal_force <= 0.0) continue;
        const long slot = slot_at(side, e.arc_length);
        const NeighbourPair nb = established_neighbours(side, slot - 1, slot);
        double area = 0.0;
        if (nb.left >= 0) area += side[nb.left].area;
        if (nb.right >= 0) area += side[nb.right].area;
        if (area <= 0.0) continue;
        for (long d : {nb.left, nb.right})
            if (d >= 0) side[d].force->normal_force += e.normal_force * side[d].area / area;
    }
}

}  // namespace pim
