// model_digest: steps moving scenes and prints one digest of every result bit per scenario.
// Two builds (another tree, other compile flags) that print the same lines step bit for bit
// alike; CTest compares them with tests/bench/model_digests.txt (docs/performance.md).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

#include "model_cases.hpp"

namespace {

using namespace handd::model;

// FNV-1a over the bytes of each value: fields one by one, never a struct's padding.
struct Digest {
    std::uint64_t h = 1469598103934665603ull;
    void bytes(const void* p, std::size_t n) {
        const auto* b = static_cast<const unsigned char*>(p);
        for (std::size_t i = 0; i < n; ++i) {
            h = (h ^ b[i]) * 1099511628211ull;
        }
    }
    void num(double v) { bytes(&v, sizeof v); }
    void num(long long v) { bytes(&v, sizeof v); }
    void vec(const Vec3& v) {
        num(v.x);
        num(v.y);
        num(v.z);
    }
    void pose(const Pose& p) {
        vec(p.position);
        num(p.orientation.w);
        num(p.orientation.x);
        num(p.orientation.y);
        num(p.orientation.z);
    }
    void profile(const ContactProfile& c) {
        for (double v : {c.fc, c.fn, c.ft_norm, c.ft_reference_norm, c.fc_reference, c.mu}) {
            num(v);
        }
        vec(c.ft);
    }
};

void digestSensor(Digest& d, const SensorResult& s) {
    d.num(static_cast<long long>(s.state));
    d.num(static_cast<long long>(s.transition));
    d.num(static_cast<long long>(s.object));
    for (const Vec3* v : {&s.measured_centre, &s.corrected_centre, &s.displayed_centre, &s.normal,
                          &s.displacement}) {
        d.vec(*v);
    }
    d.profile(s.profile);
    d.num(s.residual_penetration);
    d.num(static_cast<long long>(s.limit_reached));
    d.num(static_cast<long long>(s.also_count));
    for (int j = 0; j < s.also_count; ++j) {
        const ContactResult& c = s.also[static_cast<std::size_t>(j)];
        d.num(static_cast<long long>(c.state));
        d.num(static_cast<long long>(c.transition));
        d.num(static_cast<long long>(c.object));
        d.vec(c.corrected_centre);
        d.vec(c.normal);
        d.vec(c.displacement);
        d.profile(c.profile);
    }
}

void digestResult(Digest& d, const TickResult& r) {
    for (int h = 0; h < r.hand_count; ++h) {
        const HandResult& hand = r.hands[static_cast<std::size_t>(h)];
        for (int j = 0; j < kJoints; ++j) {
            d.num(hand.measured_angles[static_cast<std::size_t>(j)]);
            d.num(hand.corrected_angles[static_cast<std::size_t>(j)]);
        }
        for (const auto& finger : hand.corrected_pose.bone) {
            for (const Pose& p : finger) {
                d.pose(p);
            }
        }
        for (int s = 0; s < hand.sensor_count; ++s) {
            digestSensor(d, hand.sensors[static_cast<std::size_t>(s)]);
        }
    }
    for (const ObjectResult& o : r.objects) {
        d.pose(o.world_from_object);
        d.vec(o.linear_increment);
        d.vec(o.angular_increment);
        d.num(static_cast<long long>(o.grasp));
        d.num(static_cast<long long>(o.hand));
    }
}

// The glove flexes every finger and the wrist circles, so that contacts start, hold, slide
// and end, objects move (kt = kr = 1 unless the case holds them) and every branch of the
// posture correction runs, not the benchmark's steady state.
void run(const char* name, bench::Bench b, Mode mode, bool move_objects, long ticks) {
    b.model.params.mode = mode;
    if (move_objects) {
        b.model.params.kt = 1.0;
        b.model.params.kr = 1.0;
    }
    Digest d;
    long touching = 0; // sensor-ticks in contact: the digest covers contacts, not just poses
    long limited = 0;  // sensor-ticks a joint limit stopped
    long moved = 0;    // object-ticks with a change reported
    for (long t = 0; t < ticks; ++t) {
        const double s = static_cast<double>(t) * 1e-3;
        for (std::size_t h = 0; h < kMaxHands; ++h) {
            for (auto& input : b.inputs) {
                TickInput& in = input[h];
                for (int f = 0; f < kFingers; ++f) {
                    for (int k = kFlex0; k <= kFlex2; ++k) {
                        in.measured[static_cast<std::size_t>(jointIndex(f, k))] =
                            0.6 + 0.7 * std::sin(2.1 * s + 0.4 * f + 0.3 * k);
                    }
                    in.measured[static_cast<std::size_t>(jointIndex(f, kAbduction))] =
                        0.1 * std::sin(1.3 * s + f);
                }
                in.world_from_tracker.position.y += 0.004 * std::cos(0.9 * s) * 1e-3;
                in.world_from_tracker.position.z += 0.003 * std::sin(1.7 * s) * 1e-3;
            }
        }
        b.step();
        digestResult(d, b.result);
        for (int h = 0; h < b.result.hand_count; ++h) {
            const HandResult& hand = b.result.hands[static_cast<std::size_t>(h)];
            for (int i = 0; i < hand.sensor_count; ++i) {
                touching += hand.sensors[static_cast<std::size_t>(i)].state != SensorState::Free;
                limited += hand.sensors[static_cast<std::size_t>(i)].limit_reached;
            }
        }
        moved += b.result.changed_count;
    }
    std::printf("%s %016llx touching=%ld limited=%ld moved=%ld\n", name,
                static_cast<unsigned long long>(d.h), touching, limited, moved);
}

} // namespace

int main(int argc, char** argv) {
    const long ticks = argc > 1 ? std::strtol(argv[1], nullptr, 10) : 4000;
    if (argc > 2 || ticks <= 0) {
        std::fprintf(stderr, "usage: %s [TICKS]\n", argv[0]);
        return 2;
    }
    run("contact15-moving", bench::contact15(), Mode::Contact, true, ticks);
    run("contact15-coupled", bench::contact15(), Mode::Coupled, true, ticks);
    run("objects100-moving", bench::objects100(), Mode::Contact, true, ticks);
    run("objects100-grasp", bench::objects100(), Mode::Grasp, true, ticks);
    run("objects1000-coupled", bench::objects1000(), Mode::Coupled, true, ticks);
    run("contact15x2-moving", bench::contact15x2(), Mode::Coupled, true, ticks);
    return 0;
}
