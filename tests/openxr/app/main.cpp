// handd_test_xr_app: the tests' OpenXR application in a process of its own (the layer's protobuf
// must not meet the test's), answering one command a line on stdin (xr_app_process.hpp).
#include <algorithm>
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <exception>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/openxr/app/xr_app.hpp"

namespace {

using namespace handd::openxr::test;

XrSpace spaceNamed(const XrApp& app, const std::string& name) {
    if (name == "local")
        return app.local();
    if (name == "view")
        return app.view();
    if (name == "stage")
        return app.stage();
    // Invalid handles, for the layer's argument checks (only without the validation layer,
    // which would refuse them itself).
    if (name == "null")
        return XR_NULL_HANDLE;
    if (name == "garbage")
        return reinterpret_cast<XrSpace>(static_cast<std::uintptr_t>(0xbad));
    throw std::runtime_error("no space " + name);
}

void printPose(const XrPosef& p) {
    std::printf(" %.9g %.9g %.9g %.9g %.9g %.9g %.9g", p.position.x, p.position.y, p.position.z,
                p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w);
}

std::int64_t monotonicNs() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// "bench N": N calls of xrLocateHandJointsEXT (right hand, in LOCAL, at the time of the call)
// and as many of xrLocateSpace (the runtime's call the layer makes in each), each timed alone;
// prints their p50, p99 and max in ns, and how many located an active hand.
void bench(XrApp& app, int n) {
    std::vector<std::int64_t> joints, spaces;
    joints.reserve(static_cast<std::size_t>(n));
    spaces.reserve(static_cast<std::size_t>(n));
    int active = 0;
    Located l;
    for (int i = 0; i < n; ++i) {
        const XrTime t = app.now();
        const std::int64_t a = monotonicNs();
        app.locate(XR_HAND_RIGHT_EXT, app.local(), t, l);
        const std::int64_t b = monotonicNs();
        app.locateSpace(app.stage(), app.local(), t);
        const std::int64_t c = monotonicNs();
        joints.push_back(b - a);
        spaces.push_back(c - b);
        active += l.active ? 1 : 0;
    }
    auto at = [](std::vector<std::int64_t>& v, double q) {
        std::sort(v.begin(), v.end());
        return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
    };
    std::printf("%" PRId64 " %" PRId64 " %" PRId64 " %" PRId64 " %" PRId64 " %" PRId64 " %d\n",
                at(joints, 0.5), at(joints, 0.99), at(joints, 1.0), at(spaces, 0.5),
                at(spaces, 0.99), at(spaces, 1.0), active);
}

// One command; false at "quit".
bool serve(XrApp& app, const std::string& line) {
    std::istringstream in(line);
    std::string command;
    in >> command;
    if (command == "quit")
        return false;
    if (command == "props") {
        std::printf("%d\n", app.supportsHandTracking() ? 1 : 0);
    } else if (command == "now") {
        std::printf("%" PRId64 "\n", static_cast<std::int64_t>(app.now()));
    } else if (command == "xrtime") {
        std::int64_t ns = 0;
        in >> ns;
        std::printf("%" PRId64 "\n", static_cast<std::int64_t>(app.xrTime(ns)));
    } else if (command == "procaddr") {
        std::string name;
        in >> name;
        std::printf("%d\n", static_cast<int>(app.procAddr(name.c_str())));
    } else if (command == "space") {
        std::string space, base;
        std::int64_t time = 0;
        in >> space >> base >> time;
        const Rigid r = app.locateSpace(spaceNamed(app, space), spaceNamed(app, base), time);
        printPose(toXr(r));
        std::printf("\n");
    } else if (command == "state") {
        std::printf("%d\n", static_cast<int>(app.sessionState()));
    } else if (command == "exit") {
        std::printf("%d\n", static_cast<int>(app.requestExit()));
    } else if (command == "bench") {
        int n = 0;
        in >> n;
        if (n < 1)
            throw std::runtime_error("bench N: N >= 1");
        bench(app, n);
    } else if (command == "locate") {
        std::string hand, base;
        std::int64_t time = 0;
        in >> hand >> base >> time;
        Located l;
        const XrResult r = app.locate(hand == "left" ? XR_HAND_LEFT_EXT : XR_HAND_RIGHT_EXT,
                                      spaceNamed(app, base), time, l);
        std::printf("%d %d", static_cast<int>(r), l.active ? 1 : 0);
        for (const XrHandJointLocationEXT& j : l.joints) {
            std::printf(" %" PRIu64, static_cast<std::uint64_t>(j.locationFlags));
            printPose(j.pose);
            std::printf(" %.9g", j.radius);
        }
        std::printf("\n");
    } else {
        std::printf("error unknown command %s\n", command.c_str());
    }
    std::fflush(stdout);
    return true;
}

} // namespace

int main(int argc, char** argv) {
    // "hands" (the default), "nohands", or "hands-noconvert" (no XR_KHR_convert_timespec_time);
    // then "unbegun" for a session never begun (never FOCUSED).
    const bool hands = !(argc > 1 && std::strcmp(argv[1], "nohands") == 0);
    const bool convert = !(argc > 1 && std::strcmp(argv[1], "hands-noconvert") == 0);
    const bool begin = !(argc > 2 && std::strcmp(argv[2], "unbegun") == 0);
    try {
        XrApp app(hands, convert, begin);
        std::printf("ready\n");
        std::fflush(stdout);
        std::string line;
        while (std::getline(std::cin, line) && serve(app, line)) {
        }
    } catch (const std::exception& e) {
        std::printf("error %s\n", e.what());
        std::fflush(stdout);
        return 1;
    }
    std::printf("bye\n");
    std::fflush(stdout);
    return failedDestructions() == 0 ? 0 : 1;
}
