// Single-contact load paths of the interface law (contact_law.hpp).
#include <string>

#include "check.hpp"
#include "pim/contact_law.hpp"

using namespace pim;

static const InterfaceParameters kParams{2.0e8, 9.0e7, 0.83, 0.0};
static const double kArea = 0.05;  // m^2
static const Vec3 kNone{};
static const Vec3 kAlongX{1.0, 0.0, 0.0};

static void elastic_normal_loading_and_unloading() {
    ContactForce c;
    update_contact(c, kParams, kArea, 1e-4, kNone);
    CHECK_NEAR(c.normal_force, kParams.normal_stiffness * kArea * 1e-4, 1e-12);
    update_contact(c, kParams, kArea, 1e-4, kNone);
    CHECK_NEAR(c.normal_force, kParams.normal_stiffness * kArea * 2e-4, 1e-12);
    update_contact(c, kParams, kArea, -2e-4, kNone);
    CHECK_NEAR(c.normal_force, 0.0, 1e-9);
    CHECK(c.gap == 0.0);
}

static void elastic_shear_loading_and_unloading() {
    ContactForce c;
    update_contact(c, kParams, kArea, 1e-3, kNone);  // press: strength 0.83 * 1e4 N
    const double fn = c.normal_force;
    update_contact(c, kParams, kArea, 0.0, 1e-5 * kAlongX);
    CHECK_NEAR(c.shear_force.x, -kParams.shear_stiffness * kArea * 1e-5, 1e-12);
    CHECK(!c.slipping);
    update_contact(c, kParams, kArea, 0.0, -1e-5 * kAlongX);
    CHECK_NEAR(c.shear_force.x, 0.0, 1e-9);
    CHECK_NEAR(c.normal_force, fn, 1e-12);
}

static void slip_at_coulomb_limit_keeps_direction() {
    for (double cohesion : {0.0, 2.0e5}) {
        InterfaceParameters p = kParams;
        p.cohesion = cohesion;
        ContactForce c;
        update_contact(c, p, kArea, 1e-3, kNone);
        const double limit = p.friction_coefficient * c.normal_force + cohesion * kArea;
        const Vec3 direction{0.6, 0.0, 0.8};  // a 3D in-plane direction (plane normal y)
        const LawResult r = update_contact(c, p, kArea, 0.0, 1.0 * direction);
        CHECK(c.slipping);
        CHECK_NEAR(norm(c.shear_force), limit, 1e-12);
        CHECK_NEAR(c.shear_force.x / norm(c.shear_force), -0.6, 1e-12);
        CHECK_NEAR(c.shear_force.z / norm(c.shear_force), -0.8, 1e-12);
        CHECK_NEAR(norm(r.shear_surplus), p.shear_stiffness * kArea - limit, 1e-9);
        // Reversal: elastic again from the limit.
        update_contact(c, p, kArea, 0.0, -1e-6 * direction);
        CHECK(!c.slipping);
        CHECK_NEAR(norm(c.shear_force), limit - p.shear_stiffness * kArea * 1e-6, 1e-9);
    }
}

// Brittle cohesion: the first slip breaks the bond, friction alone carries on; a kept
// (plastic) cohesion carries c A + mu F_n throughout.
static void brittle_cohesion_breaks_at_first_slip() {
    InterfaceParameters p = kParams;
    p.cohesion = 2.0e5;
    p.cohesion_breaks_on_slip = true;
    ContactForce c;
    update_contact(c, p, kArea, 1e-4, kNone);
    const double peak = p.friction_coefficient * c.normal_force + p.cohesion * kArea;
    const double step = 0.2 * peak / (p.shear_stiffness * kArea);
    double largest = 0.0;
    for (int i = 0; i < 10; ++i) {
        update_contact(c, p, kArea, 0.0, step * kAlongX);
        largest = std::max(largest, norm(c.shear_force));
    }
    CHECK(!c.bonded && c.slipping);
    CHECK(largest <= peak * (1 + 1e-12) && largest >= 0.8 * peak);
    CHECK_NEAR(norm(c.shear_force), p.friction_coefficient * c.normal_force, 1e-9);
    // A bond holds tension up to c A, then breaks and the contact separates.
    ContactForce d;
    const double crack_opening = p.cohesion / p.normal_stiffness;  // tension c A reached
    update_contact(d, p, kArea, -0.5 * crack_opening, kNone);
    CHECK(d.bonded);
    CHECK_NEAR(d.normal_force, -0.5 * p.cohesion * kArea, 1e-6);
    update_contact(d, p, kArea, -crack_opening, kNone);
    CHECK(!d.bonded && d.normal_force == 0.0 && d.gap > 0.0);
}

static void separation_and_recontact() {
    ContactForce c;
    update_contact(c, kParams, kArea, 1e-4, kNone);
    update_contact(c, kParams, kArea, 0.0, 1e-6 * kAlongX);
    CHECK(norm(c.shear_force) > 0.0);
    update_contact(c, kParams, kArea, -3e-4, kNone);  // open by 2e-4 beyond zero force
    CHECK(c.normal_force == 0.0);
    CHECK(norm(c.shear_force) == 0.0);
    CHECK_NEAR(c.gap, 2e-4, 1e-9);
    update_contact(c, kParams, kArea, 1.5e-4, 1e-3 * kAlongX);  // still open by 0.5e-4
    CHECK(c.normal_force == 0.0);
    CHECK(norm(c.shear_force) == 0.0);
    CHECK_NEAR(c.gap, 0.5e-4, 1e-9);
    update_contact(c, kParams, kArea, 1.5e-4, kNone);  // closes, then 1e-4 of compression
    CHECK(c.gap == 0.0);
    CHECK_NEAR(c.normal_force, kParams.normal_stiffness * kArea * 1e-4, 1e-9);
}

static void new_contact_starts_at_zero_force() {
    ContactForce c;  // created over an overlap: the overlap itself does not load it
    CHECK(c.normal_force == 0.0 && norm(c.shear_force) == 0.0);
    update_contact(c, kParams, kArea, 0.0, kNone);
    CHECK(c.normal_force == 0.0 && norm(c.shear_force) == 0.0);
}

static void rotation_into_new_plane_keeps_magnitude() {
    ContactForce c;
    c.shear_force = {3.0, 0.0, 0.0};
    const double a = 0.1;
    rotate_into_plane(c, {std::sin(a), std::cos(a), 0.0});
    CHECK_NEAR(norm(c.shear_force), 3.0, 1e-12);
    CHECK_NEAR(dot(c.shear_force, Vec3{std::sin(a), std::cos(a), 0.0}), 0.0, 1e-12);
}

static void validation_names_parameter_and_unit() {
    bool threw = false;
    try {
        InterfaceParameters{-1.0, 1.0, 0.5, 0.0}.validate();
    } catch (const std::invalid_argument& e) {
        threw = std::string(e.what()).find("normal_stiffness") != std::string::npos &&
                std::string(e.what()).find("N/m^3") != std::string::npos;
    }
    CHECK(threw);
}

// Dilation (PFC smooth joint): each step of slip adds k_n A tan(psi) slip to the normal
// force; sticking adds nothing; psi = 0 is the plain law to the last bit.
static void dilation_raises_the_normal_force_while_slipping() {
    InterfaceParameters p{2e8, 1e8, 0.5, 0.0};
    p.dilation_angle_deg = 10.0;
    InterfaceParameters plain = p;
    plain.dilation_angle_deg = 0.0;
    const double area = 0.5;
    ContactForce c, d;
    update_contact(c, p, area, 1e-4, {});
    update_contact(d, plain, area, 1e-4, {});
    CHECK_NEAR(c.normal_force, 2e8 * area * 1e-4, 1e-12);   // 1e4 N, no slip yet
    // A shear step below the limit (mu F_n = 5e3 N): stick, no dilation.
    update_contact(c, p, area, 0.0, {-5e-5, 0.0, 0.0});
    CHECK(!c.slipping);
    CHECK_NEAR(c.normal_force, 1e4, 1e-12);
    // Past the limit: trial 1e8 * 0.5 * 2e-4 = 1e4 N against 5e3 N, slip = 5e3 / (k_s A).
    update_contact(c, p, area, 0.0, {-1.5e-4, 0.0, 0.0});
    update_contact(d, plain, area, 0.0, {-2e-4, 0.0, 0.0});
    CHECK(c.slipping && d.slipping);
    const double slip = 5e3 / (1e8 * area);
    CHECK_NEAR(c.normal_force, 1e4 + 2e8 * area * std::tan(10.0 * kPi / 180.0) * slip, 1e-12);
    CHECK_NEAR(c.shear_force.x, 5e3, 1e-12);   // the step's limit used the old normal force
    CHECK(d.normal_force == 1e4);
    // Bad input names the parameter and its unit.
    InterfaceParameters bad = p;
    bad.dilation_angle_deg = 90.0;
    bool threw = false;
    try { bad.validate(); } catch (const std::invalid_argument& e) {
        threw = std::string(e.what()).find("dilation_angle_deg") != std::string::npos &&
                std::string(e.what()).find("deg") != std::string::npos;
    }
    CHECK(threw);
}

int main() {
    dilation_raises_the_normal_force_while_slipping();
    elastic_normal_loading_and_unloading();
    elastic_shear_loading_and_unloading();
    slip_at_coulomb_limit_keeps_direction();
    brittle_cohesion_breaks_at_first_slip();
    separation_and_recontact();
    new_contact_starts_at_zero_force();
    rotation_into_new_plane_keeps_magnitude();
    validation_names_parameter_and_unit();
    TEST_MAIN_END();
}
