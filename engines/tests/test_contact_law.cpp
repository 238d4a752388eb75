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

// ---- Boundary values of the law, on numbers exact in binary (every sum below is exact) ----
// k_n A = 2^23 N/m, k_s A = 2^22 N/m, c A = 4096 N, mu = 0.5; displacements in units of
// u = 2^-12 m.
static const InterfaceParameters kExact{134217728.0, 67108864.0, 0.5, 65536.0};
static const double kExactArea = 0.0625;
static const double kU = 1.0 / 4096.0;
static Vec3 xy(double x, double y) { return {x, y, 0.0}; }

// A plane turned by a about z (tangent (cos a, sin a), normal (-sin a, cos a)): the stored
// shear force turns with it as a vector, sign and length kept.
static void rotation_into_new_plane_carries_the_vector() {
    for (double a : {0.1, -0.1, 0.5}) {
        const Vec3 n = xy(-std::sin(a), std::cos(a)), t = xy(std::cos(a), std::sin(a));
        ContactForce forward, backward;
        forward.shear_force = xy(3.0, 0.0);
        backward.shear_force = xy(-2.0, 0.0);
        rotate_into_plane(forward, n);
        rotate_into_plane(backward, n);
        CHECK_VEC_NEAR(forward.shear_force, 3.0 * t, 1e-12);
        CHECK_VEC_NEAR(backward.shear_force, -2.0 * t, 1e-12);
    }
    ContactForce in_plane_already;  // already in the plane: untouched
    in_plane_already.shear_force = xy(4.0, 3.0);
    rotate_into_plane(in_plane_already, xy(-0.6, 0.8));
    CHECK_VEC_NEAR(in_plane_already.shear_force, xy(4.0, 3.0), 1e-15);
    ContactForce none;  // no force: none created
    rotate_into_plane(none, xy(0.0, 1.0));
    CHECK_VEC_NEAR(none.shear_force, xy(0.0, 0.0), 0.0);
}

// An open contact carries nothing, not even its cohesion, until the gap has closed; at the
// exact closing it touches with zero normal force (and holds shear by cohesion), and only
// the closure beyond the gap loads the normal spring.
static void open_contact_carries_nothing_until_its_gap_has_closed() {
    const InterfaceParameters& p = kExact;
    const double a = kExactArea;
    const Vec3 shear_step = xy(kU / 4.0, 0.0);  // k_s A times it: 256 N
    ContactForce c;
    update_contact(c, p, a, kU, {});  // 2048 N
    update_contact(c, p, a, 0.0, shear_step);
    CHECK(c.normal_force == 2048.0);
    CHECK_VEC_NEAR(c.shear_force, xy(-256.0, 0.0), 0.0);
    update_contact(c, p, a, -3.0 * kU, {});  // 1 u to zero force, then opens by 2 u
    CHECK(c.normal_force == 0.0 && c.gap == 2.0 * kU);
    CHECK_VEC_NEAR(c.shear_force, xy(0.0, 0.0), 0.0);
    update_contact(c, p, a, kU, shear_step);  // half closed, sheared: still nothing
    CHECK(c.normal_force == 0.0 && c.gap == kU);
    CHECK_VEC_NEAR(c.shear_force, xy(0.0, 0.0), 0.0);
    CHECK(!c.slipping);
    const double short_of_closing = kU - kU / 256.0;
    update_contact(c, p, a, short_of_closing, shear_step);  // just short: still nothing
    CHECK(c.normal_force == 0.0 && c.gap == kU / 256.0);
    CHECK_VEC_NEAR(c.shear_force, xy(0.0, 0.0), 0.0);
    update_contact(c, p, a, kU / 256.0, shear_step);  // exactly closed: touching, no load
    CHECK(c.gap == 0.0 && c.normal_force == 0.0);
    CHECK_VEC_NEAR(c.shear_force, xy(-256.0, 0.0), 0.0);  // cohesion 4096 N holds it
    update_contact(c, p, a, kU, shear_step);  // beyond the gap: the spring again
    CHECK(c.normal_force == 2048.0);
    CHECK_VEC_NEAR(c.shear_force, xy(-512.0, 0.0), 0.0);
}

// Once a gap has closed it is forgotten: the next opening is measured from the new
// zero-force position, not from a remembered (negative) gap.
static void a_closed_gap_is_forgotten() {
    const InterfaceParameters& p = kExact;
    const double a = kExactArea;
    ContactForce c;
    update_contact(c, p, a, kU, {});         // 2048 N
    update_contact(c, p, a, -2.0 * kU, {});  // opens by 1 u
    CHECK(c.normal_force == 0.0 && c.gap == kU);
    update_contact(c, p, a, 2.0 * kU, {});   // closes it and compresses by 1 u
    CHECK(c.normal_force == 2048.0 && c.gap == 0.0);
    update_contact(c, p, a, -0.5 * kU, {});  // partly unloaded
    CHECK(c.normal_force == 1024.0);
    update_contact(c, p, a, -kU, {});        // 0.5 u to zero force, opens by 0.5 u
    CHECK(c.normal_force == 0.0 && c.gap == 0.5 * kU);
    update_contact(c, p, a, 0.25 * kU, {});  // half that gap closed: still open
    CHECK(c.normal_force == 0.0 && c.gap == 0.25 * kU);
    update_contact(c, p, a, 0.25 * kU, {});  // exactly closed
    CHECK(c.normal_force == 0.0 && c.gap == 0.0);
    update_contact(c, p, a, 0.5 * kU, {});
    CHECK(c.normal_force == 1024.0);
}

// The Coulomb limit: a shear force exactly at mu F_n sticks, a hair above slips back onto
// the limit along its own direction, and the surplus is the vector difference.
static void coulomb_limit_boundary_sticks_at_and_slips_above() {
    InterfaceParameters p = kExact;
    p.cohesion = 0.0;
    const double a = kExactArea;
    ContactForce c;
    update_contact(c, p, a, 5.0 * kU / 4.0, {});  // 2560 N: limit 1280 N
    CHECK(c.normal_force == 2560.0);
    LawResult r = update_contact(c, p, a, 0.0, xy(3.0 * kU / 4.0, kU));  // trial (-768, -1024)
    CHECK(!c.slipping);                                                  // |F_s| = 1280: at
    CHECK_VEC_NEAR(c.shear_force, xy(-768.0, -1024.0), 0.0);             // the limit, sticks
    CHECK_VEC_NEAR(r.shear_surplus, xy(0.0, 0.0), 0.0);
    r = update_contact(c, p, a, 0.0, xy(3.0 * kU / 4096.0, kU / 1024.0));  // + (0.75, 1) N
    CHECK(c.slipping);
    CHECK_VEC_NEAR(c.shear_force, xy(-768.0, -1024.0), 1e-12);
    CHECK_VEC_NEAR(r.shear_surplus, xy(-0.75, -1.0), 1e-9);
    r = update_contact(c, p, a, 0.0, xy(-3.0 * kU / 4.0, -kU));  // back: elastic from the limit
    CHECK(!c.slipping);
    CHECK_VEC_NEAR(c.shear_force, xy(0.0, 0.0), 1e-12);
}

// A bonded contact in tension (brittle cohesion) holds shear up to c A: tension takes no
// friction, but it takes none away either. At c A it sticks, bonded; a hair above, the bond
// breaks.
static void bonded_contact_in_tension_holds_shear_up_to_its_cohesion() {
    InterfaceParameters p = kExact;
    p.cohesion_breaks_on_slip = true;
    const double a = kExactArea;
    ContactForce c;
    update_contact(c, p, a, -kU / 4.0, {});  // 512 N of tension, within c A = 4096 N
    CHECK(c.bonded && c.normal_force == -512.0);
    update_contact(c, p, a, 0.0, xy(kU * 4.0, 0.0));  // k_s A times it: 4096 N, exactly c A
    CHECK(c.bonded && !c.slipping);
    CHECK_VEC_NEAR(c.shear_force, xy(-4096.0, 0.0), 0.0);
    update_contact(c, p, a, 0.0, xy(kU / 1024.0, 0.0));  // 4 N more: the bond breaks
    CHECK(!c.bonded && c.slipping);
    CHECK_VEC_NEAR(c.shear_force, xy(0.0, 0.0), 0.0);  // friction alone, no compression
}

// A brittle bond breaking in a small shear step: the released cohesion is a drop of
// strength, not a slide, so dilation counts only the excess over the step's starting limit.
static void dilation_at_a_bond_break_counts_the_slide_only() {
    InterfaceParameters p{2e8, 1e8, 0.5, 4096.0 / 0.5, true};   // c A = 4096 N at A = 0.5
    p.dilation_angle_deg = 10.0;
    const double area = 0.5;
    ContactForce c;
    update_contact(c, p, area, 2e-5, {});          // F_n = 2000 N; limit 1000 + 4096 N
    update_contact(c, p, area, 0.0, {-1.0e-4, 0.0, 0.0});   // 5000 N: still bonded
    CHECK(c.bonded && !c.slipping);
    const double fn = c.normal_force;
    update_contact(c, p, area, 0.0, {-0.04e-4, 0.0, 0.0});  // trial 5200 N > 5096: breaks
    CHECK(!c.bonded && c.slipping);
    CHECK_NEAR(c.shear_force.x, 0.5 * 2000.0, 1e-9);        // friction alone now
    const double slide = (5200.0 - 5096.0) / (1e8 * area);   // not (5200 - 1000) / (k_s A)
    CHECK_NEAR(c.normal_force, fn + 2e8 * area * std::tan(10.0 * kPi / 180.0) * slide, 1e-9);
}

// A dilation that ends: with a slip limit s_d the contact opens by tan(psi) s up to s_d,
// closes again by as much up to 2 s_d, then slides flat. The slip is read from outside
// the law: the imposed shear displacement minus the shear spring's stretch F_s / (k_s A).
static void dilation_with_a_slip_limit_peaks_and_ends() {
    InterfaceParameters p{2e8, 1e8, 0.5, 0.0};
    p.dilation_angle_deg = 10.0;
    p.dilation_slip_limit = 1e-4;
    const double area = 0.5, kn_a = 2e8 * area, ks_a = 1e8 * area;
    const double tan_psi = std::tan(10.0 * kPi / 180.0);
    auto triangle = [&](double s) { return s <= 1e-4 ? s : std::max(0.0, 2e-4 - s); };
    ContactForce c;
    update_contact(c, p, area, 1e-4, {});   // F_n = 1e4 N
    const double f0 = c.normal_force;
    double imposed = 0.0, peak = 0.0, slip_at_peak = 0.0;
    for (int i = 0; i < 4000; ++i) {         // 4e-4 m of shear in 1e-7 m steps
        update_contact(c, p, area, 0.0, {-1e-7, 0.0, 0.0});
        imposed += 1e-7;
        const double slip = imposed - norm(c.shear_force) / ks_a;
        CHECK(std::fabs(c.slip_distance - slip) <= 1e-15);   // m, absolute
        CHECK_NEAR(c.normal_force, f0 + kn_a * tan_psi * triangle(slip), 1e-6);
        if (c.normal_force > peak) peak = c.normal_force, slip_at_peak = slip;
    }
    CHECK_NEAR(peak, f0 + kn_a * tan_psi * 1e-4, 1e-6 * peak);     // at s_d, as much as psi
    CHECK(std::fabs(slip_at_peak - 1e-4) <= 2e-7);
    CHECK(c.slip_distance > 2e-4);
    CHECK_NEAR(c.normal_force, f0, 1e-9);                          // flat past 2 s_d
    CHECK_NEAR(c.shear_force.x, 0.5 * f0, 1e-9);
    // Bad input names the parameter and its unit.
    InterfaceParameters bad = p;
    bad.dilation_slip_limit = -1e-3;
    bool threw = false;
    try { bad.validate(); } catch (const std::invalid_argument& e) {
        threw = std::string(e.what()).find("dilation_slip_limit") != std::string::npos &&
                std::string(e.what()).find(" m,") != std::string::npos;
    }
    CHECK(threw);
}

int main() {
    dilation_with_a_slip_limit_peaks_and_ends();
    dilation_at_a_bond_break_counts_the_slide_only();
    dilation_raises_the_normal_force_while_slipping();
    elastic_normal_loading_and_unloading();
    elastic_shear_loading_and_unloading();
    slip_at_coulomb_limit_keeps_direction();
    brittle_cohesion_breaks_at_first_slip();
    separation_and_recontact();
    new_contact_starts_at_zero_force();
    rotation_into_new_plane_keeps_magnitude();
    validation_names_parameter_and_unit();
    rotation_into_new_plane_carries_the_vector();
    open_contact_carries_nothing_until_its_gap_has_closed();
    a_closed_gap_is_forgotten();
    coulomb_limit_boundary_sticks_at_and_slips_above();
    bonded_contact_in_tension_holds_shear_up_to_its_cohesion();
    TEST_MAIN_END();
}
