// The force-displacement law of one interface contact (Weng et al., section "bolt-rock
// interface"; the PFC smooth-joint update resolved on the interface plane):
//
//   F_n  := F_n + k_n A dU_n                    dU_n: closure increment along the normal
//   F_s' := F_s - k_s A dU_s                    dU_s: shear increment in the plane
//   |F_s'| <= F_s* = mu F_n + c A  ->  F_s = F_s'            (stick)
//   otherwise                      ->  F_s = F_s' F_s*/|F_s'|  (slip, direction kept)
//
// No tension (but see InterfaceParameters::cohesion_breaks_on_slip: a bonded contact holds
// tension up to c A until its bond breaks): once the sides separate the contact carries no force and remembers the
// opening (gap) so that it carries force again only after the gap has closed.
// The formulation is incremental: a contact created over overlapping particles starts
// at zero force.
#pragma once
#include <algorithm>
#include <cmath>

#include "pim/parameters.hpp"
#include "pim/vec.hpp"

namespace pim {

constexpr double kPi = 3.14159265358979323846;

struct ContactForce {
    double normal_force = 0.0;  // N, compression positive, along the interface normal
    Vec3 shear_force;           // N, acting on the rock side, in the interface plane
    double gap = 0.0;           // m, opening beyond the zero-force position (separated)
    bool slipping = false;      // shear force at the Coulomb limit after the last update
    bool bonded = true;         // cohesion intact (always, unless cohesion_breaks_on_slip)
    double slip_distance = 0.0; // m, slip accumulated while slipping (drives the dilation)
};

// Normal opening (m) that dilation gives a contact over a slip `slip` after a slip
// distance s: tan(psi) slip without an end; with a slip limit s_d the opening follows a
// triangle of s, tan(psi) s up to s_d, back to 0 at 2 s_d, then 0 (the rib is behind).
inline double dilation_opening(const InterfaceParameters& p, double s, double slip) {
    const double t = std::tan(p.dilation_angle_deg * kPi / 180.0);
    const double sd = p.dilation_slip_limit;
    if (sd <= 0.0) return t * slip;
    auto profile = [&](double x) { return t * (x <= sd ? x : std::max(0.0, 2.0 * sd - x)); };
    return profile(s + slip) - profile(s);
}

// Shear and normal increments of one step and the surplus the Coulomb limit removed.
struct LawResult {
    Vec3 shear_surplus;  // F_s' - F_s on slip, else zero (N)
};

// Carry the stored shear force into the current interface plane (rigid rotation of the
// plane must not create or destroy shear force).
inline void rotate_into_plane(ContactForce& c, Vec3 unit_normal) {
    const double before = norm(c.shear_force);
    if (before == 0.0) return;
    Vec3 projected = in_plane(c.shear_force, unit_normal);
    const double after = norm(projected);
    c.shear_force = after > 0.0 ? (before / after) * projected : Vec3{};
}

inline double shear_strength(const InterfaceParameters& p, const ContactForce& c, double area) {
    return p.friction_coefficient * std::max(c.normal_force, 0.0) +
           (c.bonded ? p.cohesion * area : 0.0);
}

// Tension a contact can carry (N): a brittle-cohesion bond holds up to c A (its tensile
// strength taken equal to the cohesion); otherwise none.
inline double tensile_strength(const InterfaceParameters& p, const ContactForce& c, double area) {
    return c.bonded && p.cohesion_breaks_on_slip ? p.cohesion * area : 0.0;
}

// Cap the shear force at the Coulomb limit, keeping its direction; returns the surplus.
inline Vec3 apply_coulomb_limit(ContactForce& c, double strength) {
    const double magnitude = norm(c.shear_force);
    if (magnitude <= strength) { c.slipping = false; return {}; }
    const Vec3 trial = c.shear_force;
    c.shear_force = magnitude > 0.0 ? (strength / magnitude) * trial : Vec3{};
    c.slipping = true;
    return trial - c.shear_force;
}

// The Coulomb limit of a contact, whatever changed its shear force (the law, or a
// correction that moved force to it): a brittle-cohesion bond whose limit is exceeded
// breaks, and the contact is capped again at friction alone. Returns the surplus.
inline Vec3 cap_shear(ContactForce& c, const InterfaceParameters& p, double area) {
    const Vec3 trial = c.shear_force;
    apply_coulomb_limit(c, shear_strength(p, c, area));
    if (c.slipping && c.bonded && p.cohesion_breaks_on_slip) {
        c.bonded = false;  // the bond broke: friction alone from now on
        apply_coulomb_limit(c, shear_strength(p, c, area));
        c.slipping = true;
    }
    return trial - c.shear_force;
}

// One step of the law. area: the contact's share of the interface (m^2);
// closure: normal closure increment (m, positive when the sides approach);
// shear_increment: relative shear displacement of the rock side (m, in the plane).
inline LawResult update_contact(ContactForce& c, const InterfaceParameters& p, double area,
                                double closure, Vec3 shear_increment) {
    LawResult out;
    // Normal: an open contact first closes its gap; only the rest loads the spring.
    double effective_closure = closure;
    if (c.gap > 0.0) {
        c.gap -= closure;
        effective_closure = c.gap < 0.0 ? -c.gap : 0.0;
        if (c.gap < 0.0) c.gap = 0.0;
    }
    const double kn_area = p.normal_stiffness * area;
    const double trial_normal = c.normal_force + kn_area * effective_closure;
    if (trial_normal < -tensile_strength(p, c, area) || (c.gap > 0.0)) {
        // Separated: no tension, no friction; remember how far it opened.
        if (trial_normal < 0.0) c.gap += -trial_normal / kn_area;
        c.normal_force = 0.0;
        c.shear_force = {};
        c.slipping = false;
        if (p.cohesion_breaks_on_slip) c.bonded = false;
        return out;
    }
    c.normal_force = trial_normal;
    c.shear_force -= p.shear_stiffness * area * shear_increment;
    const double strength_before = shear_strength(p, c, area);
    const double trial_magnitude = norm(c.shear_force);
    out.shear_surplus = cap_shear(c, p, area);
    // Dilation: the slip of this step is the excess over the limit the step started
    // with (a bond's released cohesion is a drop of strength, not a slide) over k_s A;
    // the interface opens by the change of dilation_opening over it, against the normal
    // spring (closing again past a slip limit, never into tension).
    if (c.slipping && p.dilation_angle_deg > 0.0) {
        const double slip =
            std::max(0.0, trial_magnitude - strength_before) / (p.shear_stiffness * area);
        const double opening = dilation_opening(p, c.slip_distance, slip);
        c.slip_distance += slip;
        if (opening >= 0.0)
            c.normal_force += kn_area * opening;
        else if (c.normal_force > 0.0)
            c.normal_force = std::max(0.0, c.normal_force + kn_area * opening);
    }
    return out;
}

}  // namespace pim
