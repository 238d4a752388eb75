// The whole driver on small hand-made scenes: balance, objectivity, installation, and the
// macroscopic interface stiffness and strength that the PIM claims.
#include <limits>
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
    TEST_MAIN_END();
}
