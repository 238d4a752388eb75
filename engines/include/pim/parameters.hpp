// Interface parameters and the switches of the PIM corrections.
#pragma once
#include <cmath>
#include <stdexcept>
#include <string>

namespace pim {

// Micro-parameters of a bolt-rock interface (Weng et al., the four interface values).
struct InterfaceParameters {
    double normal_stiffness = 0.0;      // k_n,sj: normal stiffness per area, N/m^3
    double shear_stiffness = 0.0;       // k_s,sj: shear stiffness per area, N/m^3
    double friction_coefficient = 0.0;  // mu, -
    double cohesion = 0.0;              // c_sj: cohesion as a stress, Pa (N/m^2)
    // Brittle cohesion, as PFC's bonded smooth joint: a contact's cohesion is a bond that
    // carries shear up to c A + mu F_n and tension up to c A (tensile strength taken equal
    // to the cohesion) and breaks when either is exceeded, leaving friction alone; only
    // contacts present when the bolt is installed are bonded. false: cohesion is kept while slipping
    // (perfectly plastic Mohr-Coulomb, the law as the paper writes it).
    bool cohesion_breaks_on_slip = false;
    // Dilation angle psi (deg), PFC's smooth-joint dilation: while a contact slips, its
    // normal force grows by k_n A tan(psi) times the slip of the step (the interface
    // opening as rough surfaces ride over each other, against the rock that confines it).
    // 0: no dilation.
    double dilation_angle_deg = 0.0;
    // Slip (m) over which a contact dilates, as a rib or asperity of that half-length is
    // ridden over: for the next as much slip the contact closes again by the same angle
    // (the rib passed, or sheared off), then slides flat. So the dilation ends, and the
    // load it added peaks at this slip. 0: no end (dilation for as long as it slips).
    double dilation_slip_limit = 0.0;

    // Throws std::invalid_argument naming the parameter and its unit.
    void validate() const {
        require(normal_stiffness > 0, "normal_stiffness", "N/m^3", "> 0", normal_stiffness);
        require(shear_stiffness > 0, "shear_stiffness", "N/m^3", "> 0", shear_stiffness);
        require(friction_coefficient >= 0, "friction_coefficient", "-", ">= 0",
                friction_coefficient);
        require(cohesion >= 0, "cohesion", "Pa", ">= 0", cohesion);
        require(dilation_angle_deg >= 0 && dilation_angle_deg < 90, "dilation_angle_deg", "deg",
                "in [0, 90)", dilation_angle_deg);
        require(dilation_slip_limit >= 0, "dilation_slip_limit", "m", ">= 0",
                dilation_slip_limit);
    }

    static void require(bool ok, const char* name, const char* unit, const char* rule,
                        double value) {
        if (!ok || !std::isfinite(value))
            throw std::invalid_argument(std::string("interface ") + name + " must be finite and " +
                                        rule + " " + unit + ", got " + std::to_string(value));
    }
};

// Each PIM correction can be switched off alone; all off is the plain smooth-joint law
// (per-contact area pi*min(R_rock, r_bolt)^2, forces purely incremental and local).
struct Corrections {
    bool area_equalization = true;
    bool normal_stiffness_adjustment = true;
    bool shear_stiffness_adjustment = true;
    bool surplus_force_recapture = true;
    bool normal_force_redistribution = true;
    // The paper's fourth, shear force compensation, is not here: corrections.hpp says why.

    static Corrections none() {
        return {false, false, false, false, false};
    }
};

}  // namespace pim
