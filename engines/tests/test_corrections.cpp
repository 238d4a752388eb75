// Each PIM correction alone, on hand-made rows of contacts on one bolt face.
#include <random>
#include <vector>

#include "check.hpp"
#include "pim/correction_steps.hpp"
#include "pim/corrections.hpp"

using namespace pim;

static const InterfaceParameters kParams{2.0e8, 9.0e7, 0.5, 0.0};
static const Vec3 kNormal{0.0, 1.0, 0.0};

struct Row {
    std::vector<ContactForce> forces;
    std::vector<SideContact> side;
    explicit Row(const std::vector<double>& s, double half = 0.5) : forces(s.size()) {
        for (std::size_t k = 0; k < s.size(); ++k)
            side.push_back({&forces[k], s[k], half, 1.0, 1.0, kNormal, false});
    }
    double total_shear() const {
        double t = 0;
        for (auto& f : forces) t += f.shear_force.x;
        return t;
    }
    double total_normal() const {
        double t = 0;
        for (auto& f : forces) t += f.normal_force;
        return t;
    }
};

static void areas_sum_to_interface_area_for_any_arrangement() {
    std::mt19937 rng(7);
    for (double mean_radius : {0.05, 0.125, 0.3125}) {
        std::uniform_real_distribution<double> radius(0.5 * mean_radius, 1.5 * mean_radius);
        const double length = 10.0, thickness = 0.2;
        std::vector<double> s;
        std::vector<double> halves;
        for (double x = 0.0; x < length + mean_radius;) {  // overlapping shadows
            const double r = radius(rng);
            s.push_back(x);
            halves.push_back(r);
            x += r;
        }
        std::vector<ContactForce> f(s.size());
        std::vector<SideContact> side;
        for (std::size_t k = 0; k < s.size(); ++k)
            side.push_back({&f[k], s[k], halves[k], 0.0, 0.0, kNormal, false});
        equalize_areas(side, length, thickness);
        double total = 0.0;
        for (auto& c : side) total += c.area;
        CHECK_NEAR(total, length * thickness, 1e-12);
    }
    // A gap in the row is not interface area: two isolated particles own their shadows.
    ContactForce f[2];
    std::vector<SideContact> side{{&f[0], 1.0, 0.3, 0, 0, kNormal, false},
                                  {&f[1], 5.0, 0.3, 0, 0, kNormal, false}};
    equalize_areas(side, 10.0, 1.0);
    CHECK_NEAR(side[0].area, 0.6, 1e-12);
    CHECK_NEAR(side[1].area, 0.6, 1e-12);
}

static void stiffness_adjustment_follows_area() {
    for (bool on : {true, false}) {
        Row row({1.0});
        row.forces[0].normal_force = 100.0;
        row.forces[0].shear_force = {10.0, 0, 0};
        row.side[0].previous_area = 1.0;
        row.side[0].area = 2.0;
        adjust_stiffness(row.side, on, on);
        CHECK_NEAR(row.forces[0].normal_force, on ? 200.0 : 100.0, 1e-12);
        CHECK_NEAR(row.forces[0].shear_force.x, on ? 20.0 : 10.0, 1e-12);
    }
}

static void surplus_goes_to_nearest_sticking_neighbours() {
    Row row({0.5, 1.5, 2.5, 3.5, 4.5});
    for (auto& f : row.forces) f.normal_force = 100.0;  // limit 50 N each
    row.forces[2].shear_force = {50.0, 0, 0};
    row.forces[2].slipping = true;
    std::vector<Vec3> surplus(5);
    surplus[2] = {30.0, 0, 0};
    recapture_surplus(row.side, surplus, {}, kParams);
    CHECK_NEAR(row.forces[1].shear_force.x, 15.0, 1e-12);
    CHECK_NEAR(row.forces[3].shear_force.x, 15.0, 1e-12);
    CHECK_NEAR(row.total_shear(), 80.0, 1e-12);
    // A neighbour at its limit passes the rest on; nothing is lost while anyone sticks.
    Row full({0.5, 1.5, 2.5});
    for (auto& f : full.forces) f.normal_force = 100.0;
    full.forces[0].shear_force = {45.0, 0, 0};
    full.forces[1].shear_force = {50.0, 0, 0};
    full.forces[1].slipping = true;
    std::vector<Vec3> s2(3);
    s2[1] = {40.0, 0, 0};
    recapture_surplus(full.side, s2, {}, kParams);
    CHECK_NEAR(full.forces[0].shear_force.x, 50.0, 1e-12);
    CHECK_NEAR(full.forces[2].shear_force.x, 35.0, 1e-12);
    // Everybody at the limit: the surplus is lost (the face slips as a whole).
    Row all({0.5, 1.5});
    for (auto& f : all.forces) f.normal_force = 100.0, f.shear_force = {50.0, 0, 0},
                               f.slipping = true;
    std::vector<Vec3> s3{{10.0, 0, 0}, {10.0, 0, 0}};
    recapture_surplus(all.side, s3, {}, kParams);
    CHECK_NEAR(all.total_shear(), 100.0, 1e-12);
    // An ended contact's shear force goes to the contacts either side of where it was.
    Row ended_row({0.5, 2.5});
    for (auto& f : ended_row.forces) f.normal_force = 100.0;
    recapture_surplus(ended_row.side, {Vec3{}, Vec3{}}, {{1.5, 0.0, {20.0, 0, 0}}}, kParams);
    CHECK_NEAR(ended_row.forces[0].shear_force.x, 10.0, 1e-12);
    CHECK_NEAR(ended_row.forces[1].shear_force.x, 10.0, 1e-12);
}

// A new contact takes its area's share of its neighbours' normal force; the face's totals
// are kept, and the shear force stays where it was (no shear force compensation).
static void new_contact_takes_neighbours_normal_force_and_total_is_kept() {
    Row row({0.5, 1.5, 2.5});
    row.forces[0].normal_force = 100.0, row.forces[0].shear_force = {20.0, 0, 0};
    row.forces[2].normal_force = 300.0, row.forces[2].shear_force = {40.0, 0, 0};
    row.side[1].is_new = true;
    row.side[1].area = 0.5;
    const double shear_before = row.total_shear(), normal_before = row.total_normal();
    share_normal_with_new_contacts(row.side);
    // Its area's share, 0.5 / (0.5 + 1 + 1), of the neighbours' 400 N; each keeps 0.8.
    CHECK_NEAR(row.forces[1].normal_force, 0.2 * 400.0, 1e-12);
    CHECK_NEAR(row.forces[0].normal_force, 80.0, 1e-12);
    CHECK_NEAR(row.forces[2].normal_force, 240.0, 1e-12);
    CHECK_VEC_NEAR(row.forces[1].shear_force, Vec3{}, 0.0);
    CHECK_VEC_NEAR(row.forces[0].shear_force, (Vec3{20.0, 0.0, 0.0}), 0.0);
    CHECK_VEC_NEAR(row.forces[2].shear_force, (Vec3{40.0, 0.0, 0.0}), 0.0);
    CHECK_NEAR(row.total_shear(), shear_before, 1e-12);
    CHECK_NEAR(row.total_normal(), normal_before, 1e-12);
}

static void an_unloaded_neighbour_never_goes_negative() {
    Row row({0.5, 1.5, 2.5});
    row.forces[0].normal_force = 0.0;  // one neighbour carries nothing
    row.forces[2].normal_force = 300.0, row.forces[2].shear_force = {40.0, 0, 0};
    row.side[1].is_new = true;
    row.side[1].area = 3.0;             // and the newcomer is large
    share_normal_with_new_contacts(row.side);
    CHECK(row.forces[0].normal_force >= 0.0);
    CHECK(row.forces[2].normal_force >= 0.0 && row.forces[2].shear_force.x >= 0.0);
    CHECK_NEAR(row.total_normal(), 300.0, 1e-12);
    CHECK_NEAR(row.total_shear(), 40.0, 1e-12);
}

static void ended_contact_normal_force_goes_to_neighbours() {
    Row row({0.5, 2.5});
    row.side[1].area = 3.0;
    redistribute_ended_normal_forces(row.side, {{1.5, 40.0, {}}});
    CHECK_NEAR(row.forces[0].normal_force, 10.0, 1e-12);
    CHECK_NEAR(row.forces[1].normal_force, 30.0, 1e-12);
}

static void packing_roughness_gaps_are_shared_openings_are_not() {
    ContactForce f[3];
    // 0.2 m between the first two shadows (< 2 (0.3 + 0.3)): shared; 2.7 m to the third: an
    // opening.
    std::vector<SideContact> side{{&f[0], 1.0, 0.3, 0, 0, kNormal, false},
                                  {&f[1], 1.8, 0.3, 0, 0, kNormal, false},
                                  {&f[2], 5.1, 0.3, 0, 0, kNormal, false}};
    equalize_areas(side, 10.0, 1.0);
    CHECK_NEAR(side[0].area, 0.7, 1e-12);  // [0.7, 1.4]: the boundary is mid-gap
    CHECK_NEAR(side[1].area, 0.7, 1e-12);  // [1.4, 2.1]
    CHECK_NEAR(side[2].area, 0.6, 1e-12);
}

static Vec3 xy(double x, double y) { return {x, y, 0.0}; }

// Areas of a hand-made row of (arc length, shadow half-length) on a 10 m interface, 1 m thick.
static std::vector<double> equalized(const std::vector<std::pair<double, double>>& row) {
    std::vector<ContactForce> f(row.size());
    std::vector<SideContact> side;
    for (std::size_t k = 0; k < row.size(); ++k)
        side.push_back({&f[k], row[k].first, row[k].second, 0, 0, kNormal, false});
    equalize_areas(side, 10.0, 1.0);
    std::vector<double> areas;
    for (auto& c : side) areas.push_back(c.area);
    return areas;
}

// The area rule's boundary: a gap up to the two shadows' lengths together, 2 (h1 + h2), is
// shared at the midpoint of the two positions; a hair wider and each owns its shadow.
static void area_rule_shares_gaps_up_to_twice_the_two_shadows() {
    const double hair = 1.0 / (1 << 20);
    // Two shadows of half-length 0.25 (lengths 0.5 + 0.5): the gap bound is 1.0 m.
    // The first shadow is [0.75, 1.25]; the second starts at s - 0.25.
    auto pair_at = [&](double s) { return equalized({{1.0, 0.25}, {s, 0.25}}); };
    std::vector<double> a = pair_at(2.5);  // gap exactly 1.0: shared, boundary at 1.75
    CHECK_NEAR(a[0], 1.0, 1e-15);
    CHECK_NEAR(a[1], 1.0, 1e-15);
    a = pair_at(2.5 - hair);  // a hair below: shared
    CHECK_NEAR(a[0], 1.0 - 0.5 * hair, 1e-15);
    CHECK_NEAR(a[1], 1.0 - 0.5 * hair, 1e-15);
    a = pair_at(2.5 + hair);  // a hair above: an opening
    CHECK_NEAR(a[0], 0.5, 1e-15);
    CHECK_NEAR(a[1], 0.5, 1e-15);
    a = pair_at(2.25);  // gap 0.75, between one and two shadows' lengths: shared at 1.625
    CHECK_NEAR(a[0], 0.875, 1e-15);
    CHECK_NEAR(a[1], 0.875, 1e-15);
    // Unequal shadows, 0.5 and 1.0 m long: the bound is 1.5 m, whichever comes first.
    a = equalized({{1.0, 0.25}, {3.25, 0.5}});  // gap [1.25, 2.75] exactly 1.5: shared
    CHECK_NEAR(a[0], 1.375, 1e-15);             // [0.75, 2.125]
    CHECK_NEAR(a[1], 1.625, 1e-15);             // [2.125, 3.75]
    a = equalized({{1.0, 0.25}, {3.25 + hair, 0.5}});
    CHECK_NEAR(a[0], 0.5, 1e-15);
    CHECK_NEAR(a[1], 1.0, 1e-15);
    a = equalized({{1.0, 0.5}, {3.25, 0.25}});  // gap [1.5, 3.0] exactly 1.5: shared
    CHECK_NEAR(a[0], 1.625, 1e-15);             // [0.5, 2.125]
    CHECK_NEAR(a[1], 1.375, 1e-15);             // [2.125, 3.5]
    a = equalized({{1.0, 0.5}, {3.25 + hair, 0.25}});
    CHECK_NEAR(a[0], 1.0, 1e-15);
    CHECK_NEAR(a[1], 0.5, 1e-15);
}

// A new contact that takes normal force is closed: whatever opening its force remembers is
// cleared, so it carries that force at once and the next closure adds k_n A du to it.
static void new_contact_taking_normal_force_forgets_its_gap() {
    Row row({0.5, 1.5, 2.5});
    row.forces[0].normal_force = 100.0;
    row.forces[2].normal_force = 300.0;
    row.side[1].is_new = true;
    row.side[1].area = 0.5;
    row.forces[1].gap = 1e-3;  // a remembered opening of 1 mm
    share_normal_with_new_contacts(row.side);
    ContactForce& fresh = row.forces[1];
    CHECK_NEAR(fresh.normal_force, 80.0, 1e-12);  // 0.5 / 2.5 of 400 N
    CHECK(fresh.gap == 0.0);
    update_contact(fresh, kParams, 0.5, 0.0, xy(1e-7, 0.0));  // no closure: keeps its 80 N
    CHECK_NEAR(fresh.normal_force, 80.0, 1e-12);
    CHECK_VEC_NEAR(fresh.shear_force, xy(-kParams.shear_stiffness * 0.5 * 1e-7, 0.0), 1e-12);
    update_contact(fresh, kParams, 0.5, 1e-6, {});
    CHECK_NEAR(fresh.normal_force, 80.0 + kParams.normal_stiffness * 0.5 * 1e-6, 1e-12);
}

// The suffix rows of the correction table, run as the driver runs them on one face.
struct Face {
    std::vector<ContactForce> forces;
    std::vector<EndedContact> ended;
    InterfaceParameters params;
    SideStep step;
    Face(InterfaceParameters p, const std::vector<double>& s, Vec3 normal)
        : forces(s.size()), params(p) {
        for (std::size_t k = 0; k < s.size(); ++k)
            step.view.push_back({&forces[k], s[k], 0.5, 1.0, 1.0, normal, false});
        step.surplus.assign(s.size(), Vec3{});
        step.ended = &ended;
        step.params = &params;
        step.interface_length = 10.0;
        step.slab_thickness = 1.0;
    }
    void run_suffix(const Corrections& c) {
        for (const CorrectionStep& row : kCorrectionSteps)
            if (row.stage == Stage::suffix && row.enabled(c)) row.apply(step, c);
    }
};

// After force has moved to a newcomer, every contact is back within its Coulomb limit: a
// donor that gave normal force (and so strength) but kept more shear than its new limit is
// capped along its own direction and marked slipping; a contact that slipped in the law
// stays marked; one within its limit is untouched.
static void suffix_rows_leave_every_contact_within_its_limit() {
    const Vec3 n = xy(-0.6, 0.8), t = xy(0.8, 0.6);
    {   // Normal force redistribution (the shear stays with the donors).
        Corrections c;
        Face face(kParams, {0.5, 1.5, 2.5, 5.5}, n);  // mu 0.5, no cohesion
        auto& f = face.forces;
        face.step.view[1].is_new = true;
        f[0].normal_force = 300.0, f[0].shear_force = 150.0 * t;  // at its limit
        f[2].normal_force = 100.0, f[2].shear_force = 20.0 * t;   // well within
        f[3].normal_force = 100.0, f[3].shear_force = 50.0 * t, f[3].slipping = true;  // far
        face.run_suffix(c);
        CHECK_NEAR(f[1].normal_force, 400.0 / 3.0, 1e-12);
        CHECK_NEAR(f[0].normal_force, 200.0, 1e-12);
        CHECK_NEAR(f[2].normal_force, 200.0 / 3.0, 1e-12);
        CHECK_VEC_NEAR(f[1].shear_force, xy(0.0, 0.0), 0.0);
        CHECK_VEC_NEAR(f[0].shear_force, 100.0 * t, 1e-12);  // capped at 0.5 * 200 N
        CHECK(f[0].slipping);
        CHECK_VEC_NEAR(f[2].shear_force, 20.0 * t, 1e-12);   // limit 33.3 N: untouched
        CHECK(!f[2].slipping);
        CHECK_VEC_NEAR(f[3].shear_force, 50.0 * t, 1e-12);   // not a donor: untouched,
        CHECK(f[3].slipping);                                // still marked slipping
    }
    {   // Brittle cohesion: bonded donors below their limits (99%), a newcomer arriving
        // after installation (not bonded), which takes normal force but no shear.
        InterfaceParameters p{2.0e8, 9.0e7, 0.5, 100.0, true};  // c A = 100 N
        Face face(p, {0.5, 1.5, 2.5}, n);
        auto& f = face.forces;
        face.step.view[1].is_new = true;
        f[1].bonded = false;
        f[0].normal_force = 300.0, f[0].shear_force = 247.5 * t;  // limit 250 N
        f[2].normal_force = 100.0, f[2].shear_force = 148.5 * t;  // limit 150 N
        face.run_suffix(Corrections{});
        // Normal: a third of 400 N to the newcomer, the donors keep 2/3 of theirs.
        CHECK_NEAR(f[1].normal_force, 400.0 / 3.0, 1e-12);
        CHECK_NEAR(f[0].normal_force, 200.0, 1e-12);
        CHECK_NEAR(f[2].normal_force, 200.0 / 3.0, 1e-12);
        CHECK_VEC_NEAR(f[1].shear_force, Vec3{}, 0.0);
        CHECK(!f[1].slipping);
        // The first donor keeps 247.5 N, above its new limit 0.5 * 200 + 100 = 200 N: its
        // brittle bond breaks, and it is capped at friction alone, 0.5 * 200 N.
        CHECK_VEC_NEAR(f[0].shear_force, 100.0 * t, 1e-12);
        CHECK(f[0].slipping && !f[0].bonded);
        // The second keeps 148.5 N, above 0.5 * 200/3 + 100 = 133.3 N: broken too, friction
        // alone, 0.5 * 200/3 N.
        CHECK_VEC_NEAR(f[2].shear_force, (100.0 / 3.0) * t, 1e-12);
        CHECK(f[2].slipping && !f[2].bonded);
    }
}

int main() {
    packing_roughness_gaps_are_shared_openings_are_not();
    areas_sum_to_interface_area_for_any_arrangement();
    stiffness_adjustment_follows_area();
    surplus_goes_to_nearest_sticking_neighbours();
    new_contact_takes_neighbours_normal_force_and_total_is_kept();
    ended_contact_normal_force_goes_to_neighbours();
    an_unloaded_neighbour_never_goes_negative();
    area_rule_shares_gaps_up_to_twice_the_two_shadows();
    new_contact_taking_normal_force_forgets_its_gap();
    suffix_rows_leave_every_contact_within_its_limit();
    TEST_MAIN_END();
}
