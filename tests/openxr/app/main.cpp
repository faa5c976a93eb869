// handd_test_xr_app: the tests' OpenXR application in a process of its own (the layer's protobuf
// must not meet the test's), answering one command a line on stdin (xr_app_process.hpp).
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <sstream>
#include <string>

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
    throw std::runtime_error("no space " + name);
}

void printPose(const XrPosef& p) {
    std::printf(" %.9g %.9g %.9g %.9g %.9g %.9g %.9g", p.position.x, p.position.y, p.position.z,
                p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w);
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
    const bool hands = !(argc > 1 && std::strcmp(argv[1], "nohands") == 0);
    try {
        XrApp app(hands);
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
