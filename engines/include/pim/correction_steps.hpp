// The PIM corrections as one table of named steps, in their fixed order (the driver,
// interface_system.hpp, runs the prefix rows before the law and the suffix rows after it,
// on each face of each bolt). The algorithms are in corrections.hpp; each row says when
// it runs and which switch of Corrections turns it on.
//
// To add a correction: write its algorithm on a face (a SideStep) in corrections.hpp,
// give it a switch in Corrections (parameters.hpp) and in the binding (src/binding.cpp),
// and add a row below at its stage, in the order it must run: a prefix row sees this
// step's contacts and areas before the law updates the forces, a suffix row the forces
// after it. Test it alone (tests/test_corrections.cpp) and through the driver.
#pragma once
#include <vector>

#include "pim/corrections.hpp"
#include "pim/parameters.hpp"

namespace pim {

struct InterfaceContact;

// One face of one bolt during a step, as the stages see it.
struct SideStep {
    std::vector<InterfaceContact*> members;  // sorted along the interface
    std::vector<SideContact> view;           // the corrections' view of the members
    std::vector<Vec3> surplus;               // what the law's Coulomb limit removed (N)
    std::vector<EndedContact>* ended = nullptr;  // contacts of this face that ended
    const InterfaceParameters* params = nullptr;
    double interface_length = 0.0;  // m
    double slab_thickness = 0.0;    // m
};

enum class Stage { prefix, suffix };

struct CorrectionStep {
    const char* name;
    Stage stage;
    bool (*enabled)(const Corrections&);
    void (*apply)(SideStep&, const Corrections&);
};

// After the corrections that move force, donors and receivers must respect their Coulomb
// limits again (a brittle bond pushed past its limit breaks); a contact that slipped in
// the law stays marked as slipping.
inline void recheck_coulomb_limits(SideStep& side) {
    for (SideContact& c : side.view) {
        const bool slipped = c.force->slipping;
        cap_shear(*c.force, *side.params, c.area);
        c.force->slipping = c.force->slipping || slipped;
    }
}

inline const CorrectionStep kCorrectionSteps[] = {
    // 1. contact area equalization (without it each contact keeps pi min(R, r)^2)
    {"area_equalization", Stage::prefix,
     [](const Corrections& c) { return c.area_equalization; },
     [](SideStep& s, const Corrections&) {
         equalize_areas(s.view, s.interface_length, s.slab_thickness);
     }},
    // 2. normal and shear stiffness adjustment (the shear part also moves the force's
    //    point of action to the particle's centre: interface_system.hpp)
    {"stiffness_adjustment", Stage::prefix,
     [](const Corrections& c) {
         return c.normal_stiffness_adjustment || c.shear_stiffness_adjustment;
     },
     [](SideStep& s, const Corrections& c) {
         adjust_stiffness(s.view, c.normal_stiffness_adjustment, c.shear_stiffness_adjustment);
     }},
    // 3. surplus force recapture
    {"surplus_force_recapture", Stage::suffix,
     [](const Corrections& c) { return c.surplus_force_recapture; },
     [](SideStep& s, const Corrections&) {
         recapture_surplus(s.view, s.surplus, *s.ended, *s.params);
     }},
    // (4. shear force compensation: not a correction here, corrections.hpp says why)
    // 5a. normal force redistribution to new contacts
    {"normal_force_redistribution (new contacts)", Stage::suffix,
     [](const Corrections& c) { return c.normal_force_redistribution; },
     [](SideStep& s, const Corrections&) { share_normal_with_new_contacts(s.view); }},
    // 5b. normal force redistribution from ended contacts
    {"normal_force_redistribution (ended contacts)", Stage::suffix,
     [](const Corrections& c) { return c.normal_force_redistribution; },
     [](SideStep& s, const Corrections&) { redistribute_ended_normal_forces(s.view, *s.ended); }},
    // closing: the Coulomb limits again, after force moved between contacts
    {"coulomb_recheck", Stage::suffix,
     [](const Corrections& c) { return c.normal_force_redistribution; },
     [](SideStep& s, const Corrections&) { recheck_coulomb_limits(s); }},
};

}  // namespace pim
