// The whole driver on small hand-made scenes: balance, objectivity, installation, and the
// macroscopic interface stiffness and strength that the PIM claims.
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "check.hpp"
#include "pim/interface_system.hpp"

using namespace pim;

static const InterfaceParameters kParams{2.0e8, 9.0e7, 0.6, 1.0e4};

struct Scene {
    InterfaceSystem system;
    std::vector<Vec3> nodes;
    std::vector<RockParticle> rocks;
    std::vector<std::pair<int, std::size_t>> pairs;
    StepForces last;
    Scene(Corrections c, double thickness) : system(kParams, c, thickness) {}
    Scene(InterfaceParameters p, Corrections c, double thickness) : system(p, c, thickness) {}
    void add_straight_bolt(Vec3 a, Vec3 b, double radius, int count) {
        const int bolt = system.add_bolt(radius, count);
        for (int i = 0; i < count; ++i) nodes.push_back(a + (double(i) / (count - 1)) * (b - a));
        for (std::size_t k = 0; k < rocks.size(); ++k) pairs.push_back({bolt, k});
    }
    void step() { last = system.step(nodes, rocks, pairs); }
    void move_rocks(Vec3 d) {
        for (auto& r : rocks) r.position += d;
    }
};

// One face of a bolt along x from 0 to 10 m, covered by random particles resting on it
// at a fixed overlap, then pressed and sheared together by a uniform displacement.
static Scene sheared_face(Corrections corrections, double mean_radius, unsigned seed,
                          double closure, double shear) {
    const double bolt_radius = 0.15, thickness = 2.0 * mean_radius;
    Scene scene(corrections, thickness);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> radius(0.7 * mean_radius, 1.3 * mean_radius);
    std::uniform_real_distribution<double> overlap(0.05 * mean_radius, 0.5 * mean_radius);
    long id = 0;
    for (double x = 0.0; x < 10.0;) {
        const double r = radius(rng);
        x += r;
        scene.rocks.push_back({id++, {x, bolt_radius + r - overlap(rng), 0.0}, r, 0.0});
        x += r;
    }
    scene.add_straight_bolt({0.15, 0.0, 0.0}, {9.85, 0.0, 0.0}, bolt_radius, 33);
    scene.step();  // install
    scene.move_rocks({0.0, -closure, 0.0});
    scene.step();
    scene.move_rocks({shear, 0.0, 0.0});
    scene.step();
    return scene;
}

static double total_rock_force(const Scene& s, int axis) {
    double t = 0;
    for (auto& f : s.last.rock_force) t += axis == 0 ? f.x : f.y;
    return t;
}

static void newtons_third_law_and_moment_balance() {
    Scene s = sheared_face(Corrections{}, 0.4, 1, 1e-4, 2e-5);
    Vec3 force, moment;
    for (std::size_t k = 0; k < s.rocks.size(); ++k) {
        force += s.last.rock_force[k];
        moment += cross(s.rocks[k].position, s.last.rock_force[k]) + s.last.rock_torque[k];
    }
    double scale = 0;
    for (std::size_t k = 0; k < s.nodes.size(); ++k) {
        force += s.last.node_force[k];
        moment += cross(s.nodes[k], s.last.node_force[k]);
        scale += norm(s.last.node_force[k]);
    }
    CHECK(scale > 0.0);
    CHECK(norm(force) <= 1e-12 * scale);
    CHECK(std::fabs(moment.z) <= 1e-10 * scale * 10.0);
}

static void installation_over_overlaps_gives_zero_force() {
    Scene s = sheared_face(Corrections{}, 0.4, 2, 0.0, 0.0);
    for (auto& f : s.last.rock_force) CHECK(norm(f) == 0.0);
    CHECK(!s.system.contacts().empty());
}

static void rigid_rotation_of_a_loaded_pair_creates_no_force() {
    Scene s = sheared_face(Corrections{}, 0.4, 3, 1e-4, 2e-5);
    std::vector<double> fn, fs;
    for (auto& kv : s.system.contacts())
        fn.push_back(kv.second.force.normal_force), fs.push_back(norm(kv.second.force.shear_force));
    const Vec3 centre{5.0, 0.0, 0.0};
    const double step_angle = 0.01;  // rad per step, 30 steps
    auto rotate = [&](Vec3 p) {
        const Vec3 d = p - centre;
        return centre + Vec3{std::cos(step_angle) * d.x - std::sin(step_angle) * d.y,
                             std::sin(step_angle) * d.x + std::cos(step_angle) * d.y, 0.0};
    };
    for (int i = 0; i < 30; ++i) {
        for (auto& n : s.nodes) n = rotate(n);
        for (auto& r : s.rocks) r.position = rotate(r.position), r.rotation_increment = step_angle;
        s.step();
    }
    std::size_t k = 0;
    for (auto& kv : s.system.contacts()) {
        CHECK_NEAR(kv.second.force.normal_force, fn[k], 1e-6);
        CHECK_NEAR(norm(kv.second.force.shear_force), fs[k], 1e-6);
        ++k;
    }
    CHECK(k == fn.size());
}

// The PIM's claim at the contact level: with the corrections, the face's stiffness and
// strength are the input ones for any particle size and arrangement; without, they are not.
static void macroscopic_stiffness_and_strength_do_not_depend_on_particles() {
    const double interface_area_per_thickness = 10.0;  // m, the bolt's length
    double off_min = 1e9, off_max = 0;
    for (double mean_radius : {0.08, 0.2, 0.5}) {
        for (unsigned seed : {1u, 2u, 3u}) {
            for (bool on : {true, false}) {
                const Corrections c = on ? Corrections{} : Corrections::none();
                const double closure = 1e-4, shear = 1e-6;
                Scene s = sheared_face(c, mean_radius, seed, closure, shear);
                const double area = interface_area_per_thickness * s.system.slab_thickness();
                const double sigma = total_rock_force(s, 1) / area;
                const double ks_macro = -total_rock_force(s, 0) / area / shear;
                // The face moved by the shear: a sliver (shear / 10 m) at one end is bare.
                if (on) {
                    CHECK_NEAR(sigma, kParams.normal_stiffness * closure, 1e-6);
                    CHECK_NEAR(ks_macro, kParams.shear_stiffness, 1e-6);
                } else {
                    off_min = std::min(off_min, ks_macro / kParams.shear_stiffness);
                    off_max = std::max(off_max, ks_macro / kParams.shear_stiffness);
                }
                // Shear far past the limit: strength = mu * sigma + c over the whole face.
                s.move_rocks({5e-3, 0.0, 0.0});
                s.step();
                const double tau = -total_rock_force(s, 0) / area;
                const double sigma_now = total_rock_force(s, 1) / area;
                if (on)
                    CHECK_NEAR(tau, kParams.friction_coefficient * sigma_now + kParams.cohesion,
                               1e-3);  // 5 mm of 10 m bare after the slide
            }
        }
    }
    std::printf("corrections off: ks_macro/ks in [%.3f, %.3f]\n", off_min, off_max);
    CHECK(off_max - off_min > 0.1);  // the plain law depends on the particles
}

// Shear stiffness adjustment: a particle rolling on the bolt loads the interface spring only
// when the force acts on the bolt surface (adjustment off), by lever * rotation.
static void rolling_particle_loads_the_spring_only_without_adjustment() {
    for (bool on : {true, false}) {
        Corrections c;
        c.shear_stiffness_adjustment = on;
        Scene s(c, 0.5);
        s.rocks.push_back({0, {5.0, 0.15 + 0.25 - 0.02, 0.0}, 0.25, 0.0});
        s.add_straight_bolt({0.15, 0.0, 0.0}, {9.85, 0.0, 0.0}, 0.15, 33);
        s.step();
        s.move_rocks({0.0, -1e-4, 0.0});
        s.step();
        s.rocks[0].rotation_increment = 1e-4;
        s.step();
        const InterfaceContact& contact = s.system.contacts().begin()->second;
        const double lever = 0.15 - (0.15 + 0.25 - 0.02 - 1e-4);  // bolt surface - centre
        const double expected = on ? 0.0 : kParams.shear_stiffness * contact.area * 1e-4 * lever;
        CHECK_NEAR(norm(contact.force.shear_force), std::fabs(expected), 1e-6);
        CHECK(on ? norm(s.last.rock_torque[0]) == 0.0 : norm(s.last.rock_torque[0]) > 0.0);
    }
}

// Surplus force recapture, on and off, in the driver: one particle barely pressed slips
// early; with recapture its neighbours take its surplus, so the face's shear force stays
// k_s A u until the face's total strength is reached.
static void recapture_keeps_the_face_elastic_until_its_total_strength() {
    for (bool on : {true, false}) {
        Corrections c;
        c.surplus_force_recapture = on;
        InterfaceParameters p{2.0e8, 9.0e7, 0.6, 0.0};
        InterfaceSystem system(p, c, 1.0);
        std::vector<RockParticle> rocks;
        const double radius = 0.5, bolt_radius = 0.15;
        for (int k = 0; k < 5; ++k)
            rocks.push_back({k, {1.0 + 1.0 * k, bolt_radius + radius - 0.1, 0.0}, radius, 0.0});
        system.add_bolt(bolt_radius, 2);
        std::vector<Vec3> nodes{{0.15, 0.0, 0.0}, {5.85, 0.0, 0.0}};
        std::vector<std::pair<int, std::size_t>> pairs;
        for (std::size_t k = 0; k < rocks.size(); ++k) pairs.push_back({0, k});
        system.step(nodes, rocks, pairs);
        for (std::size_t k = 0; k < rocks.size(); ++k)  // the middle one barely pressed
            rocks[k].position.y -= (k == 2 ? 1e-6 : 1e-4);
        system.step(nodes, rocks, pairs);
        double strength = 0.0;
        for (auto& kv : system.contacts()) strength += p.friction_coefficient * kv.second.force.normal_force;
        const double shear = 2e-6;  // the middle contact's limit is passed, the face's is not
        for (auto& r : rocks) r.position.x += shear;
        StepForces f = system.step(nodes, rocks, pairs);
        double total = 0.0, area = 0.0;
        for (auto& v : f.rock_force) total -= v.x;
        for (auto& kv : system.contacts()) area += kv.second.area;
        CHECK(total < strength);
        if (on)
            CHECK_NEAR(total, p.shear_stiffness * area * shear, 1e-9);
        else
            CHECK(total < 0.95 * p.shear_stiffness * area * shear);
    }
}

// Area equalization off: every contact has the smooth joint's pi * min(R, r_bolt)^2.
static void plain_areas_without_equalization() {
    Scene s(Corrections::none(), 1.0);
    s.rocks.push_back({0, {5.0, 0.15 + 0.4 - 0.05, 0.0}, 0.4, 0.0});
    s.add_straight_bolt({0.15, 0.0, 0.0}, {9.85, 0.0, 0.0}, 0.15, 33);
    s.step();
    CHECK_NEAR(s.system.contacts().begin()->second.area, 3.14159265358979 * 0.15 * 0.15, 1e-12);
}

// Brittle cohesion in the driver: a face of touching particles, no normal load, sheared in
// small steps. The face holds c L t (every contact bonded at installation), then its bonds
// break and, with no normal force, it carries nothing; a particle that arrives after the
// installation is not bonded.
static void brittle_cohesion_holds_c_L_t_then_breaks() {
    InterfaceParameters p{2.0e8, 9.0e7, 0.6, 1.0e5, true};
    InterfaceSystem system(p, Corrections{}, 1.0);
    std::vector<RockParticle> rocks;
    const double radius = 0.5, bolt_radius = 0.15;
    for (int k = 0; k < 5; ++k)
        rocks.push_back({k, {1.0 + 1.0 * k, bolt_radius + radius - 0.01 * (k + 1), 0.0}, radius,
                         0.0});
    rocks.push_back({9, {3.0, -(bolt_radius + radius + 0.3), 0.0}, radius, 0.0});  // not yet
    system.add_bolt(bolt_radius, 2);
    std::vector<Vec3> nodes{{0.15, 0.0, 0.0}, {5.85, 0.0, 0.0}};
    std::vector<std::pair<int, std::size_t>> pairs;
    for (std::size_t k = 0; k < rocks.size(); ++k) pairs.push_back({0, k});
    system.step(nodes, rocks, pairs);  // install
    rocks.back().position.y += 0.35;   // the late particle touches the other face
    double area = 0.0, largest = 0.0, last = 0.0;
    for (int i = 0; i < 400; ++i) {
        for (std::size_t k = 0; k + 1 < rocks.size(); ++k) rocks[k].position.x += 2e-5;
        StepForces f = system.step(nodes, rocks, pairs);
        double total = 0.0;
        for (std::size_t k = 0; k + 1 < rocks.size(); ++k) total -= f.rock_force[k].x;
        largest = std::max(largest, total);
        last = total;
        if (i == 0) {
            area = 0.0;
            for (auto& kv : system.contacts())
                if (kv.second.rock_id != 9) area += kv.second.area;
        }
    }
    for (auto& kv : system.contacts())
        if (kv.second.rock_id == 9) CHECK(!kv.second.force.bonded);
    CHECK(area > 0.0);
    CHECK_NEAR(largest, p.cohesion * area, 0.02 * p.cohesion * area);
    CHECK(std::abs(last) < 1e-9 * p.cohesion * area);
}

// Bad input stops the step before any force is computed, naming what is wrong.
static void non_finite_positions_are_refused() {
    for (int what = 0; what < 3; ++what) {
        Scene s = sheared_face(Corrections{}, 0.4, 1, 0.0, 0.0);
        if (what == 0) s.nodes[3].y = std::nan("");
        if (what == 1) s.rocks[2].position.x = std::numeric_limits<double>::infinity();
        if (what == 2) s.rocks[1].rotation_increment = std::nan("");
        bool threw = false;
        try {
            s.step();
        } catch (const std::invalid_argument& e) {
            threw = std::string(e.what()).find(what == 0 ? "bolt node" : "rock particle") !=
                    std::string::npos;
        }
        CHECK(threw);
    }
}

static Vec3 xy(double x, double y) { return {x, y, 0.0}; }

static Vec3 turned(Vec3 v, double angle) {
    return {std::cos(angle) * v.x - std::sin(angle) * v.y,
            std::sin(angle) * v.x + std::cos(angle) * v.y, v.z};
}

static const InterfaceContact& contact_of(const Scene& s, long rock_id) {
    for (auto& kv : s.system.contacts())
        if (kv.second.rock_id == rock_id) return kv.second;
    static InterfaceContact none;
    CHECK(false && "no contact for this rock");
    return none;
}

// Particles on both faces of a bolt along x, pressed and sheared (sticking) in opposite
// directions on the two faces.
static Scene two_loaded_faces(Corrections c) {
    Scene s(c, 0.8);
    long id = 0;
    for (int k = 0; k < 12; ++k) s.rocks.push_back({id++, xy(0.5 + 0.8 * k, 0.45), 0.4, 0.0});
    for (int k = 0; k < 11; ++k) s.rocks.push_back({id++, xy(0.9 + 0.8 * k, -0.47), 0.4, 0.0});
    s.add_straight_bolt({0.15, 0.0, 0.0}, {9.85, 0.0, 0.0}, 0.15, 33);
    s.step();
    for (auto& r : s.rocks) r.position.y += r.position.y > 0 ? -1e-4 : 1e-4;
    s.step();
    for (auto& r : s.rocks) r.position.x += r.position.y > 0 ? 2e-5 : -1e-5;
    s.step();
    return s;
}

// A rigid rotation of bolt and rock together turns every force with them: the normal
// forces are kept, the stored shear forces (and so the forces on the bodies) turn by the
// angle as vectors, on both faces, with the force on the bolt surface or through the
// particle's centre (shear stiffness adjustment off or on).
static void rigid_rotation_turns_every_force_with_the_pair() {
    for (bool through_centre : {true, false}) {
        Corrections c;
        c.shear_stiffness_adjustment = through_centre;
        Scene s = two_loaded_faces(c);
        std::map<long, ContactForce> before;
        std::vector<Vec3> force_before = s.last.rock_force, torque_before = s.last.rock_torque;
        for (auto& kv : s.system.contacts()) {
            before[kv.second.rock_id] = kv.second.force;
            CHECK(norm(kv.second.force.shear_force) > 1e-3 * kv.second.force.normal_force);
            CHECK(!kv.second.force.slipping);
        }
        CHECK(before.size() == s.rocks.size());
        const Vec3 centre{5.0, 0.3, 0.0};
        const double step_angle = 0.01;
        const int steps = 30;
        for (int i = 0; i < steps; ++i) {
            for (auto& n : s.nodes) n = centre + turned(n - centre, step_angle);
            for (auto& r : s.rocks)
                r.position = centre + turned(r.position - centre, step_angle),
                r.rotation_increment = step_angle;
            s.step();
        }
        const double angle = steps * step_angle;
        for (std::size_t k = 0; k < s.rocks.size(); ++k) {
            const ContactForce& now = contact_of(s, s.rocks[k].id).force;
            const ContactForce& then = before[s.rocks[k].id];
            CHECK_NEAR(now.normal_force, then.normal_force, 1e-9);
            CHECK_VEC_NEAR(now.shear_force, turned(then.shear_force, angle), 1e-8);
            CHECK_VEC_NEAR(s.last.rock_force[k], turned(force_before[k], angle), 1e-9);
            CHECK_NEAR(s.last.rock_torque[k].z, torque_before[k].z, 1e-8);
        }
    }
}

// Shear stiffness adjustment off: a particle rolling on the bolt (counter-clockwise, by
// theta) drags its contact point along the bolt by theta times its lever, towards +x on the
// upper face and -x on the lower; the spring's force opposes that, and its moment resists the
// roll on both faces. Adjustment on: no shear force, no moment.
static void rolling_loads_the_spring_against_the_roll_on_either_face() {
    for (bool through_centre : {true, false}) {
        Corrections c;
        c.shear_stiffness_adjustment = through_centre;
        Scene s(c, 0.5);
        const double radius = 0.25, bolt_radius = 0.15, rest = bolt_radius + radius - 0.02;
        s.rocks.push_back({0, xy(5.0, rest), radius, 0.0});
        s.rocks.push_back({1, xy(5.0, -rest), radius, 0.0});
        s.add_straight_bolt({0.15, 0.0, 0.0}, {9.85, 0.0, 0.0}, bolt_radius, 33);
        s.step();
        s.rocks[0].position.y -= 1e-4;
        s.rocks[1].position.y += 1e-4;
        s.step();
        const double theta = 1e-4;
        for (auto& r : s.rocks) r.rotation_increment = theta;
        s.step();
        const double lever = rest - 1e-4 - bolt_radius;  // centre to bolt surface
        for (long id : {0L, 1L}) {
            const InterfaceContact& contact = contact_of(s, id);
            const double side = id == 0 ? 1.0 : -1.0;
            const double fn = kParams.normal_stiffness * contact.area * 1e-4;
            const double drag = 2.0 * std::sin(0.5 * theta) * lever;  // contact point's travel
            const double ks_area = kParams.shear_stiffness * contact.area;
            const double fs = through_centre ? 0.0 : -side * ks_area * drag;
            CHECK_NEAR(contact.force.normal_force, fn, 1e-9);
            CHECK_VEC_NEAR(contact.force.shear_force, xy(fs, 0.0), 1e-9);
            CHECK_VEC_NEAR(s.last.rock_force[id], xy(fs, side * fn), 1e-9);
            const double moment = through_centre ? 0.0 : -ks_area * drag * lever;
            CHECK_NEAR(s.last.rock_torque[id].z, moment, 1e-9);
            if (!through_centre) CHECK(s.last.rock_torque[id].z < 0.0);  // resists the roll
        }
    }
}

// A particle pulled off the bolt (still within reach, so the contact lives on) carries
// nothing, not even its cohesion, while the gap is open; pressed back, it carries force only
// once it is past where it left.
static void a_separated_particle_carries_force_only_after_its_gap_closes() {
    Scene s(Corrections{}, 0.5);
    s.rocks.push_back({0, xy(5.0, 0.15 + 0.4 - 0.05), 0.4, 0.0});
    s.add_straight_bolt({0.15, 0.0, 0.0}, {9.85, 0.0, 0.0}, 0.15, 33);
    const double kn_area = kParams.normal_stiffness * 0.4, ks_area = kParams.shear_stiffness * 0.4;
    auto expect = [&](Vec3 on_rock) {
        CHECK_VEC_NEAR(s.last.rock_force[0], on_rock, 1e-9);
        Vec3 on_bolt;
        for (auto& f : s.last.node_force) on_bolt += f;
        CHECK_VEC_NEAR(on_bolt, -1.0 * on_rock, 1e-9);
    };
    s.step();  // install
    expect(xy(0.0, 0.0));
    s.move_rocks(xy(0.0, -1e-4));
    s.step();
    expect(xy(0.0, kn_area * 1e-4));
    s.move_rocks(xy(1e-5, 0.0));
    s.step();
    expect(xy(-ks_area * 1e-5, kn_area * 1e-4));
    s.move_rocks(xy(0.0, 3e-4));  // 1e-4 back to zero force, then open by 2e-4
    s.step();
    expect(xy(0.0, 0.0));
    CHECK_NEAR(contact_of(s, 0).force.gap, 2e-4, 1e-9);
    s.move_rocks(xy(1e-5, -1.5e-4));  // sheared while still open by 0.5e-4
    s.step();
    expect(xy(0.0, 0.0));
    s.move_rocks(xy(0.0, -1.5e-4));  // closes, then 1e-4 of compression
    s.step();
    expect(xy(0.0, kn_area * 1e-4));
    CHECK(contact_of(s, 0).force.gap == 0.0);
}

// A newcomer between two loaded, sliding (or nearly sliding) particles takes a third of
// their normal force and none of their shear; the donors keep less strength, and none may be
// left holding more shear than its limit. (1) Frictional: the donors must be capped at mu
// times their new normal force. (2) Brittle cohesion: the newcomer arrives after
// installation, unbonded; both bonded donors are left above their limits, and break.
static void donors_are_left_within_their_limits_when_a_newcomer_arrives() {
    for (int scenario = 0; scenario < 2; ++scenario) {
        const bool brittle = scenario == 1;
        const InterfaceParameters p = brittle ? InterfaceParameters{2.0e8, 9.0e7, 0.5, 1.0e4, true}
                                              : InterfaceParameters{2.0e8, 9.0e7, 0.6, 0.0};
        Corrections c;
        Scene s(p, c, 1.0);
        const double rest = 0.15 + 0.5 - 0.05;
        // The donors end the shear step at x = 1 and 3, the newcomer arrives at x = 2.
        const double shear_first = brittle ? 2.75e-4 : 1e-3;
        const double shear_second = brittle ? 1.65e-4 : 1e-3;
        s.rocks.push_back({0, xy(1.0 - shear_first, rest), 0.5, 0.0});
        s.rocks.push_back({1, xy(3.0 - shear_second, rest), 0.5, 0.0});
        s.rocks.push_back({2, xy(2.0, 5.0), 0.5, 0.0});  // far off, for now
        s.add_straight_bolt({0.15, 0.0, 0.0}, {5.85, 0.0, 0.0}, 0.15, 2);
        s.step();  // install: shadows about [0.5, 1.5] and [2.5, 3.5] share the gap
        s.rocks[0].position.y -= brittle ? 1.5e-4 : 1e-4;  // 45 (30) kN
        s.rocks[1].position.y -= brittle ? 0.5e-4 : 1e-4;  // 15 (30) kN
        s.step();
        // At 1.5 m^2 each. Brittle: to 99% of the limits, 0.99 (0.5 F_n + c A); else far past
        // them (slip).
        s.rocks[0].position.x += shear_first;
        s.rocks[1].position.x += shear_second;
        s.step();
        s.rocks[2].position.y = rest;  // arrives between them: areas 1 m^2 each now
        s.step();
        const double newcomer = 4.0e4 / 3.0;  // a third of the donors' 40 kN
        if (!brittle) {
            // Donors: 2/3 of 30 kN by area, then 2/3 of that; shear capped at 0.6 * 13.3 kN.
            CHECK_VEC_NEAR(s.last.rock_force[0], xy(-0.6 * newcomer, newcomer), 1e-9);
            CHECK_VEC_NEAR(s.last.rock_force[1], xy(-0.6 * newcomer, newcomer), 1e-9);
            CHECK_VEC_NEAR(s.last.rock_force[2], xy(0.0, newcomer), 1e-9);
        } else {
            // At 1 m^2: donors 30 and 10 kN, shear 24.75 and 14.85 kN (cohesion 10 kN each).
            // After the newcomer's third: 20 and 6.67 kN, limits 20 and 13.3 kN, both below
            // the shear the donors keep: both brittle bonds break, friction alone remains.
            CHECK(2.475e4 > 0.5 * 2.0e4 + 1.0e4 && 1.485e4 > 0.5 * 2.0e4 / 3.0 + 1.0e4);
            CHECK_VEC_NEAR(s.last.rock_force[0], xy(-0.5 * 2.0e4, 2.0e4), 1e-9);
            CHECK_VEC_NEAR(s.last.rock_force[1], xy(-0.5 * 2.0e4 / 3.0, 2.0e4 / 3.0), 1e-9);
            CHECK_VEC_NEAR(s.last.rock_force[2], xy(0.0, newcomer), 1e-9);
        }
        for (auto& kv : s.system.contacts()) {
            const ContactForce& f = kv.second.force;
            CHECK(norm(f.shear_force) <= (1 + 1e-12) * shear_strength(p, f, kv.second.area));
        }
    }
}

// Area equalization in the driver: gaps in a row of particles up to the two shadows' lengths
// together are shared (0.9 and 0.99 m between shadows 0.5 m long), a wider one (1.01 m) is
// not; each contact's normal force is k_n A u on its own area.
static void packing_gaps_up_to_twice_the_shadows_are_shared_in_the_driver() {
    Scene s(Corrections{}, 1.0);
    const double rest = 0.15 + 0.25 - 0.05;
    for (double x : {1.0, 2.4, 3.89, 5.4})
        s.rocks.push_back({long(s.rocks.size()), xy(x, rest), 0.25, 0.0});
    s.add_straight_bolt({0.15, 0.0, 0.0}, {5.85, 0.0, 0.0}, 0.15, 2);
    s.step();
    s.move_rocks(xy(0.0, -1e-4));
    s.step();
    // Shadows [0.75, 1.25], [2.15, 2.65], [3.64, 4.14], [5.15, 5.65]; boundaries at the
    // midpoints 1.7 and 3.145; the last owns its shadow.
    const double areas[] = {1.7 - 0.75, 3.145 - 1.7, 4.14 - 3.145, 0.5};
    for (std::size_t k = 0; k < 4; ++k) {
        CHECK_NEAR(contact_of(s, long(k)).area, areas[k], 1e-9);
        const double fn = kParams.normal_stiffness * areas[k] * 1e-4;
        CHECK_VEC_NEAR(s.last.rock_force[k], xy(0.0, fn), 1e-9);
    }
}

// Where a particle projects onto its bolt: on a straight bolt at the ends and on the last
// segment; on a hairpin (the chord's guess far off) on the leg it touches.
static void particles_project_onto_the_segment_they_touch() {
    const double r = 0.15;
    std::vector<Vec3> straight;
    for (int i = 0; i < 33; ++i) straight.push_back(xy(0.15 + 9.7 * i / 32.0, 0.0));
    struct Case { double x, arc, unclamped; int segment; };
    for (const Case& c : {Case{9.7, 9.7, 9.7, 31}, Case{9.9, 9.9, 9.9, 31},
                          Case{10.05, 10.0, 10.05, 31}, Case{0.05, 0.05, 0.05, 0},
                          Case{-0.05, 0.0, -0.05, 0}, Case{5.1, 5.1, 5.1, 16}}) {
        double unclamped = 0.0;
        const AxisProjection pr = project_on_bolt(straight, 0, 33, r, xy(c.x, 0.4), unclamped);
        CHECK(pr.segment == c.segment);
        CHECK_NEAR(pr.arc_length, c.arc, 1e-12);
        CHECK_NEAR(unclamped, c.unclamped, 1e-12);
        CHECK_NEAR(pr.lateral, 0.4, 1e-12);
        CHECK_VEC_NEAR(pr.axis_point, xy(std::min(std::max(c.x, 0.0), 10.0), 0.0), 1e-12);
    }
    // Hairpin: out along y = 0 to x = 8, up to y = 2, back along y = 2 to x = 0 (1 m segments).
    std::vector<Vec3> hairpin;
    for (int i = 0; i <= 8; ++i) hairpin.push_back(xy(i, 0.0));
    hairpin.push_back(xy(8.0, 1.0));
    for (int i = 8; i >= 0; --i) hairpin.push_back(xy(i, 2.0));
    struct Bent { Vec3 x; int segment; double arc, lateral; Vec3 axis, normal; };
    for (const Bent& b : {Bent{xy(6.5, -0.3), 6, r + 6.5, -0.3, xy(6.5, 0.0), xy(0.0, 1.0)},
                          Bent{xy(6.5, 2.3), 11, r + 11.5, -0.3, xy(6.5, 2.0), xy(0.0, -1.0)},
                          Bent{xy(8.3, 1.5), 9, r + 9.5, -0.3, xy(8.0, 1.5), xy(-1.0, 0.0)},
                          Bent{xy(2.5, 0.3), 2, r + 2.5, 0.3, xy(2.5, 0.0), xy(0.0, 1.0)}}) {
        double unclamped = 0.0;
        const AxisProjection pr = project_on_bolt(hairpin, 0, hairpin.size(), r, b.x, unclamped);
        CHECK(pr.segment == b.segment);
        CHECK_NEAR(pr.arc_length, b.arc, 1e-12);
        CHECK_NEAR(pr.lateral, b.lateral, 1e-12);
        CHECK_VEC_NEAR(pr.axis_point, b.axis, 1e-12);
        CHECK_VEC_NEAR(pr.in_plane_normal, b.normal, 1e-12);
    }
}

// The same rotation while every particle is pressed a little further onto the bolt along
// the turning normal: the approach loads the normal springs only, k_n A per metre, and
// creates no shear (the mid-step lever makes rotation plus approach exact).
static void rotating_while_pressing_loads_only_the_normal_springs() {
    for (bool through_centre : {true, false}) {
        Corrections c;
        c.shear_stiffness_adjustment = through_centre;
        Scene s = two_loaded_faces(c);
        std::map<long, ContactForce> before;
        for (auto& kv : s.system.contacts()) before[kv.second.rock_id] = kv.second.force;
        const Vec3 centre{5.0, 0.3, 0.0};
        const double step_angle = 0.01, approach = 2e-6;
        const int steps = 30;
        for (int i = 0; i < steps; ++i) {
            for (auto& n : s.nodes) n = centre + turned(n - centre, step_angle);
            const Vec3 up = turned(xy(0.0, 1.0), (i + 1) * step_angle);  // the bolt's normal
            for (auto& r : s.rocks) {
                const double side = dot(r.position - s.nodes[0], up) > 0 ? 1.0 : -1.0;
                r.position =
                    centre + turned(r.position - centre, step_angle) - side * approach * up;
                r.rotation_increment = step_angle;
            }
            s.step();
        }
        for (auto& kv : s.system.contacts()) {
            const ContactForce& then = before[kv.second.rock_id];
            const double kn_area = kParams.normal_stiffness * kv.second.area;
            const ContactForce& now = kv.second.force;
            CHECK_NEAR(now.normal_force, then.normal_force + kn_area * steps * approach, 1e-9);
            CHECK_VEC_NEAR(now.shear_force, turned(then.shear_force, steps * step_angle), 1e-8);
        }
    }
}

int main() {
    non_finite_positions_are_refused();
    brittle_cohesion_holds_c_L_t_then_breaks();
    recapture_keeps_the_face_elastic_until_its_total_strength();
    plain_areas_without_equalization();
    rolling_particle_loads_the_spring_only_without_adjustment();
    newtons_third_law_and_moment_balance();
    installation_over_overlaps_gives_zero_force();
    rigid_rotation_of_a_loaded_pair_creates_no_force();
    macroscopic_stiffness_and_strength_do_not_depend_on_particles();
    rigid_rotation_turns_every_force_with_the_pair();
    rotating_while_pressing_loads_only_the_normal_springs();
    rolling_loads_the_spring_against_the_roll_on_either_face();
    a_separated_particle_carries_force_only_after_its_gap_closes();
    donors_are_left_within_their_limits_when_a_newcomer_arrives();
    packing_gaps_up_to_twice_the_shadows_are_shared_in_the_driver();
    particles_project_onto_the_segment_they_touch();
    TEST_MAIN_END();
}
