// The PIM driver: every bolt-rock interface contact of a scene, updated once per time step
// in four named stages (step()):
//   prefix  - geometry on the current (deformed) bolt, contact detection and ending, the
//             contacts of each bolt face sorted along it; then the prefix corrections;
//   law     - the force-displacement update of each established contact (contact_law.hpp);
//   suffix  - the suffix corrections, which move force between the contacts of a face;
//   scatter - the forces on the bodies.
// The corrections and their order are one table, correction_steps.hpp.
// It knows nothing of YADE or Python: positions in, forces out.
#pragma once
#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "pim/bolt_geometry.hpp"
#include "pim/contact_law.hpp"
#include "pim/correction_steps.hpp"
#include "pim/corrections.hpp"
#include "pim/parameters.hpp"

namespace pim {

// One rock particle near a bolt, as seen this step.
struct RockParticle {
    long id = 0;                      // the caller's body id
    Vec3 position;                    // centre (m), z = 0
    double radius = 0.0;              // m
    double rotation_increment = 0.0;  // rotation about +z during the last step (rad)
};

// One interface contact: a rock particle touching one bolt's interface plane.
struct InterfaceContact {
    int bolt = 0;
    long rock_id = 0;
    int side = 1;              // +1 or -1: which face of the bolt the particle presses on
    ContactForce force;
    double area = 0.0;         // m^2
    double arc_length = 0.0;   // m, from the bolt's start
    Vec3 contact_point;        // on the interface plane (m)
    Vec3 normal;               // unit normal at the contact, pointing into the rock
    Vec3 previous_rock_position;
    double lateral = 0.0;      // distance of the rock centre from the axis, rock side (m)
    bool established = false;  // false during the step it was created in
    // Set each step: where the contact sits on the bolt and which rock entry it uses.
    int segment = 0;
    double xi = 0.0;
    double lateral_now = 0.0;
    std::size_t rock_index = 0;
    bool seen = false;
};

// Forces of one step, in the caller's order of rock particles and bolt nodes.
struct StepForces {
    std::vector<Vec3> rock_force, rock_torque;  // N, N m (torque about +z in .z)
    std::vector<Vec3> node_force;               // N, on the bolt ball centres
};

class InterfaceSystem {
   public:
    InterfaceSystem(InterfaceParameters params, Corrections corrections, double slab_thickness)
        : params_(params), corrections_(corrections), slab_thickness_(slab_thickness) {
        params_.validate();
        if (!(slab_thickness > 0) || !std::isfinite(slab_thickness))
            throw std::invalid_argument("slab_thickness must be finite and > 0 m, got " +
                                        std::to_string(slab_thickness));
    }

    // Register a bolt of `node_count` balls of this radius (m); returns its index.
    int add_bolt(double radius, std::size_t node_count) {
        if (!(radius > 0) || !std::isfinite(radius))
            throw std::invalid_argument("bolt radius must be finite and > 0 m, got " +
                                        std::to_string(radius));
        if (node_count < 2) throw std::invalid_argument("a bolt needs at least 2 balls");
        bolts_.push_back({radius, total_nodes_, node_count, false});
        total_nodes_ += node_count;
        return static_cast<int>(bolts_.size()) - 1;
    }

    std::size_t node_count() const { return total_nodes_; }
    std::size_t bolt_count() const { return bolts_.size(); }
    double bolt_radius(int bolt) const { return bolts_.at(bolt).radius; }
    const InterfaceParameters& parameters() const { return params_; }
    const Corrections& corrections() const { return corrections_; }
    double slab_thickness() const { return slab_thickness_; }
    const std::unordered_map<std::uint64_t, InterfaceContact>& contacts() const {
        return contacts_;
    }

    // One time step. nodes: all bolt ball centres (bolt after bolt, as registered);
    // rocks: the particles near any bolt; pairs: (bolt, index into rocks) candidates.
    // The stages, in order: prefix (geometry, detection, ending; the prefix corrections),
    // law, suffix (the suffix corrections), scatter (forces on the bodies).
    StepForces step(const std::vector<Vec3>& nodes, const std::vector<RockParticle>& rocks,
                    const std::vector<std::pair<int, std::size_t>>& pairs) {
        check_inputs(nodes, rocks, pairs);
        if (previous_nodes_.size() != nodes.size()) previous_nodes_ = nodes;
        StepForces out;
        out.rock_force.assign(rocks.size(), Vec3{});
        out.rock_torque.assign(rocks.size(), Vec3{});
        out.node_force.assign(nodes.size(), Vec3{});
        detect(nodes, rocks, pairs);
        std::vector<SideStep>& sides = sort_into_sides(rocks);
        for (SideStep& side : sides) {
            run_corrections(side, Stage::prefix);
            law(side, nodes, rocks);
            run_corrections(side, Stage::suffix);
        }
        scatter(nodes, rocks, out);
        previous_nodes_ = nodes;
        for (auto& bolt : bolts_) bolt.installed = true;
        return out;
    }

    // The largest normal or shear stiffness (N/m) an interface contact can reach on a rock
    // particle of this radius (m): its area is at most its shadow 2R*t (equalized) or
    // pi*min(R, r)^2 (plain). Used for the critical time step.
    double max_contact_stiffness_on_rock(double rock_radius, double bolt_radius) const {
        const double area = corrections_.area_equalization
                                ? 2.0 * rock_radius * slab_thickness_
                                : plain_area(rock_radius, bolt_radius);
        return std::max(params_.normal_stiffness, params_.shear_stiffness) * area;
    }
    // The same bound for a bolt ball (N/m). Equalized: the interface it carries is at most
    // both faces of the stretch from its neighbours' midpoints plus a radius (an end ball),
    // (spacing + 2 r) on each face. Plain: at most two contacts per face load it fully, each
    // of area pi*min(R, r)^2. The factor 2 covers segment weights beyond [0, 1] on the end
    // extensions (|w| <= 1 + r / spacing <= 2).
    double max_contact_stiffness_on_node(int bolt, double ball_spacing,
                                         double largest_rock_radius) const {
        const double r = bolts_.at(bolt).radius;
        const double area = corrections_.area_equalization
                                ? 2.0 * (ball_spacing + 2.0 * r) * slab_thickness_
                                : 2.0 * 2.0 * plain_area(largest_rock_radius, r);
        return 2.0 * std::max(params_.normal_stiffness, params_.shear_stiffness) * area;
    }

   private:
    // ---- prefix: geometry on the current bolt, contact detection and ending ---------
    void check_inputs(const std::vector<Vec3>& nodes, const std::vector<RockParticle>& rocks,
                      const std::vector<std::pair<int, std::size_t>>& pairs) const {
        if (nodes.size() != total_nodes_)
            throw std::invalid_argument("expected " + std::to_string(total_nodes_) +
                                        " bolt node positions, got " +
                                        std::to_string(nodes.size()));
        for (const Vec3& n : nodes)
            if (!std::isfinite(n.x) || !std::isfinite(n.y))
                throw std::invalid_argument("a bolt node position (m) is not finite");
        for (const RockParticle& r : rocks)
            if (!std::isfinite(r.position.x) || !std::isfinite(r.position.y) ||
                !std::isfinite(r.rotation_increment) || !(r.radius > 0))
                throw std::invalid_argument("rock particle " + std::to_string(r.id) +
                                            ": position (m), rotation increment (rad) or "
                                            "radius (m) not finite and positive");
        for (const auto& [bolt, index] : pairs)
            if (bolt < 0 || bolt >= static_cast<int>(bolts_.size()) || index >= rocks.size())
                throw std::invalid_argument("candidate pair out of range");
    }

    void detect(const std::vector<Vec3>& nodes, const std::vector<RockParticle>& rocks,
                const std::vector<std::pair<int, std::size_t>>& pairs) {
        for (auto& kv : contacts_) kv.second.seen = false;
        lengths_.resize(bolts_.size());
        for (std::size_t b = 0; b < bolts_.size(); ++b)
            lengths_[b] = interface_length(nodes, bolts_[b].first, bolts_[b].count, bolts_[b].radius);
        // Per-face work lists, kept between steps so their storage is reused.
        ended_.resize(2 * bolts_.size());
        for (auto& e : ended_) e.clear();
        for (const auto& [bolt, index] : pairs) locate(bolt, rocks[index], index, nodes, ended_);
        for (auto it = contacts_.begin(); it != contacts_.end();) {
            if (!it->second.seen) {  // left the candidate list: treat as ended
                end_contact(it->second, ended_);
                it = contacts_.erase(it);
            } else {
                ++it;
            }
        }
    }

    // The contacts of each bolt face, sorted along the interface, with the corrections'
    // view of them: this step's area (plain, until area equalization replaces it) and
    // last step's (0 for a new contact).
    std::vector<SideStep>& sort_into_sides(const std::vector<RockParticle>& rocks) {
        sides_.resize(2 * bolts_.size());
        for (std::size_t si = 0; si < sides_.size(); ++si) {
            SideStep& side = sides_[si];
            side.members.clear();
            side.ended = &ended_[si];
            side.params = &params_;
            side.interface_length = lengths_[si / 2];
            side.slab_thickness = slab_thickness_;
        }
        for (auto& kv : contacts_) sides_[side_index(kv.second)].members.push_back(&kv.second);
        for (std::size_t si = 0; si < sides_.size(); ++si) {
            SideStep& side = sides_[si];
            auto& members = side.members;
            std::sort(members.begin(), members.end(), [](auto* a, auto* b) {
                return a->arc_length < b->arc_length ||
                       (a->arc_length == b->arc_length && a->rock_id < b->rock_id);
            });
            const Bolt& bolt = bolts_[si / 2];
            side.view.resize(members.size());
            for (std::size_t k = 0; k < members.size(); ++k) {
                InterfaceContact& c = *members[k];
                const RockParticle& rock = rocks[c.rock_index];
                side.view[k] = {&c.force, c.arc_length, rock.radius, 0.0,
                                c.established ? c.area : 0.0, c.normal, !c.established};
                side.view[k].area = corrections_.area_equalization
                                        ? 0.0
                                        : plain_area(rock.radius, bolt.radius);
            }
            side.surplus.assign(members.size(), Vec3{});
        }
        return sides_;
    }

    void run_corrections(SideStep& side, Stage stage) const {
        for (const CorrectionStep& c : kCorrectionSteps)
            if (c.stage == stage && c.enabled(corrections_)) c.apply(side, corrections_);
    }

    // ---- law: the force-displacement update of each established contact -------------
    void law(SideStep& side, const std::vector<Vec3>& nodes,
             const std::vector<RockParticle>& rocks) {
        for (std::size_t k = 0; k < side.members.size(); ++k) {
            InterfaceContact& c = *side.members[k];
            c.area = side.view[k].area;
            if (!c.established || c.area <= 0.0) continue;
            rotate_into_plane(c.force, c.normal);
            Vec3 shear_increment;
            const double closure = relative_increment(c, rocks[c.rock_index], nodes,
                                                      c.lateral_now, shear_increment);
            side.surplus[k] =
                update_contact(c.force, params_, c.area, closure, shear_increment).shear_surplus;
        }
    }

    // ---- scatter: forces on the bodies, equal and opposite at the contact point -------
    void scatter(const std::vector<Vec3>& nodes, const std::vector<RockParticle>& rocks,
                 StepForces& out) {
        for (auto& kv : contacts_) {
            InterfaceContact& c = kv.second;
            apply_forces(c, rocks[c.rock_index], nodes, out);
            c.previous_rock_position = rocks[c.rock_index].position;
            c.lateral = c.lateral_now;
            c.established = true;
        }
    }

    struct Bolt {
        double radius;
        std::size_t first, count;
        bool installed = false;  // false until the bolt's first step has run
    };

    static std::uint64_t key(int bolt, long rock_id) {
        return (static_cast<std::uint64_t>(bolt) << 40) ^ static_cast<std::uint64_t>(rock_id);
    }
    static std::size_t side_index(const InterfaceContact& c) {
        return 2 * static_cast<std::size_t>(c.bolt) + (c.side > 0 ? 0 : 1);
    }
    static double plain_area(double rock_radius, double bolt_radius) {
        const double r = std::min(rock_radius, bolt_radius);
        return 3.14159265358979323846 * r * r;
    }

    void end_contact(const InterfaceContact& c, std::vector<std::vector<EndedContact>>& ended) {
        if (c.established)
            ended[side_index(c)].push_back({c.arc_length, c.force.normal_force, c.force.shear_force});
    }

    // Find where a candidate sits on its bolt; create, update or end its contact.
    void locate(int bolt_index, const RockParticle& rock, std::size_t rock_index,
                const std::vector<Vec3>& nodes, std::vector<std::vector<EndedContact>>& ended) {
        const Bolt& bolt = bolts_[bolt_index];
        double unclamped = 0.0;
        const AxisProjection pr =
            project_on_bolt(nodes, bolt.first, bolt.count, bolt.radius, rock.position, unclamped);
        const double length = lengths_[bolt_index];
        const std::uint64_t k = key(bolt_index, rock.id);
        auto it = contacts_.find(k);
        const int side = it != contacts_.end() ? it->second.side : (pr.lateral >= 0 ? 1 : -1);
        const double distance = side * pr.lateral;  // from the axis, towards the rock side
        const bool on_interface = unclamped > -rock.radius && unclamped < length + rock.radius;
        const bool touching = distance < bolt.radius + rock.radius &&
                              distance > -(bolt.radius + rock.radius);
        if (!(on_interface && touching)) {
            if (it != contacts_.end()) {
                end_contact(it->second, ended);
                contacts_.erase(it);
            }
            return;
        }
        if (it == contacts_.end()) {
            InterfaceContact fresh;
            fresh.bolt = bolt_index;
            fresh.rock_id = rock.id;
            fresh.side = side;
            // Brittle cohesion bonds only what the bolt touches when it is installed.
            fresh.force.bonded = !params_.cohesion_breaks_on_slip || !bolt.installed;
            it = contacts_.emplace(k, fresh).first;
        }
        InterfaceContact& c = it->second;
        c.seen = true;
        c.segment = pr.segment;
        c.xi = pr.xi;
        c.arc_length = pr.arc_length;
        c.normal = side * pr.in_plane_normal;
        // Where the interface force acts, along the normal from the axis: on the bolt
        // surface, or (shear stiffness adjustment) through the rock particle's centre.
        c.contact_point = corrections_.shear_stiffness_adjustment
                              ? rock.position
                              : pr.axis_point + bolt.radius * c.normal;
        c.rock_index = rock_index;
        c.lateral_now = distance;
    }

    // Relative displacement of the rock side over the bolt side in the last step, at the
    // point where the force acts; returns the normal closure (m) and sets the in-plane shear
    // increment (m). Closure is the decrease of the rock centre's distance from the axis
    // (spins move that point only tangentially). Shear is the rock centre's motion relative
    // to the bolt's material point under it, along the mid-step tangent, plus the spins of
    // the particle and of the segment acting on their lever arms to the force's point. A
    // rigid motion of bolt and rock together gives zero increments.
    //
    // 2. Shear stiffness adjustment (part 2 of 2). Error corrected: a shear force acting on
    // the bolt surface, a lever arm (the distance from the particle's centre to the plane)
    // away from the centre of a rock particle, rolls the particle against its own bonds; the
    // rolling takes slip off the interface spring, so the interface looks softer than k_s by
    // an amount set by each particle's size, position and bonds. With the adjustment the
    // force acts through the particle's centre, the particle does not roll on the bolt, and
    // the spring sees the slip of the rock itself; the bolt carries the force's moment.
    double relative_increment(InterfaceContact& c, const RockParticle& rock,
                              const std::vector<Vec3>& nodes, double lateral_now,
                              Vec3& shear_increment) const {
        const std::size_t j = bolts_[c.bolt].first + c.segment;
        const Vec3 a_now = nodes[j], b_now = nodes[j + 1];
        const Vec3 a_before = previous_nodes_[j], b_before = previous_nodes_[j + 1];
        const Vec3 axis_shift = (1.0 - c.xi) * (a_now - a_before) + c.xi * (b_now - b_before);
        const Vec3 t_now = (1.0 / norm(b_now - a_now)) * (b_now - a_now);
        const Vec3 t_before = (1.0 / norm(b_before - a_before)) * (b_before - a_before);
        const Vec3 t_mid = (1.0 / norm(t_now + t_before)) * (t_now + t_before);
        const double segment_rotation = rotation_between(t_before, t_now);
        const double lateral_mid = 0.5 * (lateral_now + c.lateral);
        const bool through_centre = corrections_.shear_stiffness_adjustment;
        const double bolt_lever = through_centre ? lateral_mid : bolts_[c.bolt].radius;
        const double rock_lever = through_centre ? 0.0 : bolt_lever - lateral_mid;
        // A rotation by a moves a point at lever l by the chord 2 l sin(a/2) along the
        // mid-step tangent: using the chord keeps rigid rotations exact at any step size.
        auto chord = [](double angle) { return 2.0 * std::sin(0.5 * angle); };
        const double slide = dot(t_mid, (rock.position - c.previous_rock_position) - axis_shift) -
                             c.side * (chord(rock.rotation_increment) * rock_lever -
                                       chord(segment_rotation) * bolt_lever);
        shear_increment = slide * t_now;
        return c.lateral - lateral_now;
    }

    // Force on the rock at the contact point, and minus it on the bolt segment: split on
    // the two nodes by the segment weights, its moment about the axis as a force couple
    // (work-conjugate to the segment rotation used in relative_increment).
    void apply_forces(const InterfaceContact& c, const RockParticle& rock,
                      const std::vector<Vec3>& nodes, StepForces& out) const {
        const Vec3 on_rock = c.force.normal_force * c.normal + c.force.shear_force;
        if (on_rock.x == 0.0 && on_rock.y == 0.0) return;
        out.rock_force[c.rock_index] += on_rock;
        if (!corrections_.shear_stiffness_adjustment)  // else the force passes the centre
            out.rock_torque[c.rock_index] += cross(c.contact_point - rock.position, on_rock);
        const std::size_t j = bolts_[c.bolt].first + c.segment;
        const Vec3 r = nodes[j + 1] - nodes[j];
        const Vec3 axis_point = (1.0 - c.xi) * nodes[j] + c.xi * nodes[j + 1];
        out.node_force[j] -= (1.0 - c.xi) * on_rock;
        out.node_force[j + 1] -= c.xi * on_rock;
        const double moment = cross(c.contact_point - axis_point, -on_rock).z;
        const Vec3 couple = (moment / dot(r, r)) * cross(kOutOfPlane, r);
        out.node_force[j + 1] += couple;
        out.node_force[j] -= couple;
    }

    InterfaceParameters params_;
    Corrections corrections_;
    double slab_thickness_;
    std::vector<Bolt> bolts_;
    std::size_t total_nodes_ = 0;
    std::vector<Vec3> previous_nodes_;
    std::vector<double> lengths_;  // interface length of each bolt this step (m)
    std::vector<std::vector<EndedContact>> ended_;
    std::vector<SideStep> sides_;
    std::unordered_map<std::uint64_t, InterfaceContact> contacts_;
};

}  // namespace pim
