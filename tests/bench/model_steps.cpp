// model_steps CASE STEPS: the benchmark's model steps without the timing loop, for callgrind.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "model_cases.hpp"

// Callgrind counts instructions: run it with --toggle-collect on step() so that the set-up
// does not count, and divide by the calls of step() it prints (tests/bench/profile_model.py).
int main(int argc, char** argv) {
    using namespace handd::model::bench;
    if (argc != 3) {
        std::fprintf(stderr,
                     "usage: %s free15|contact15|objects100|objects1000|objects10000|"
                     "contact15_scene10000|contact15x2 STEPS\n",
                     argv[0]);
        return 2;
    }
    const long steps = std::strtol(argv[2], nullptr, 10);
    Bench (*make)() = std::strcmp(argv[1], "free15") == 0                 ? free15
                      : std::strcmp(argv[1], "contact15") == 0            ? contact15
                      : std::strcmp(argv[1], "objects100") == 0           ? objects100
                      : std::strcmp(argv[1], "objects1000") == 0          ? objects1000
                      : std::strcmp(argv[1], "objects10000") == 0         ? objects10000
                      : std::strcmp(argv[1], "contact15_scene10000") == 0 ? contact15Scene10000
                      : std::strcmp(argv[1], "contact15x2") == 0          ? contact15x2
                                                                          : nullptr;
    if (make == nullptr || steps <= 0) {
        std::fprintf(stderr, "%s: unknown case %s or bad step count %s\n", argv[0], argv[1],
                     argv[2]);
        return 2;
    }
    Bench b = make();
    for (long i = 0; i < steps; ++i) {
        b.step();
    }
    // The set-up's steps (contact15's warm-up) count: callgrind sees every call of step().
    std::printf("%s: %ld steps, %llu calls of step(), %d sensors touching\n", argv[1], steps,
                static_cast<unsigned long long>(b.tick), b.sensorsTouching());
    return 0;
}
