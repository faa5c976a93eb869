// The tests' OpenXR application (app/) run as a child process and driven line by line: the
// layer it loads links protobuf's generated handd.proto, which must not meet the test's own.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include <sys/types.h>

#include <openxr/openxr.h>

#include "tests/openxr/runtime/runtime_poses.hpp"

namespace handd::openxr::test {

// Points the loader at the test runtime and the two layers (Khronos's core validation layer
// nearer the application, so it checks what the application does, then handd's), the layer at
// `config`, and the validation layer's report at `validation_report`. For the apps started
// after it.
void useTestRuntime(const std::string& config, const std::string& validation_report);

// What the validation layer wrote (empty when it reported nothing).
std::string validationReport(const std::string& path);

struct Located {
    bool active = false;
    std::array<XrHandJointLocationEXT, XR_HAND_JOINT_COUNT_EXT> joints{};
};

class XrAppProcess {
public:
    // Starts the app (XR_EXT_hand_tracking and a tracker per hand when `hands`) and waits for
    // it to have created them; throws std::runtime_error with what it said when it could not.
    // Without `convert`, an application that does not enable XR_KHR_convert_timespec_time.
    // With `begin` the app runs its session on to FOCUSED, as an application does; without,
    // the session is never begun.
    explicit XrAppProcess(bool hands = true, bool convert = true, bool begin = true);
    ~XrAppProcess(); // kills it if finish() was not called
    XrAppProcess(const XrAppProcess&) = delete;
    XrAppProcess& operator=(const XrAppProcess&) = delete;

    bool supportsHandTracking();
    XrTime xrTime(std::int64_t monotonic_ns);
    XrTime now();
    // `base`: "local", "view" or "stage" ("null", "garbage": invalid handles).
    XrResult locate(XrHandEXT hand, const std::string& base, XrTime time, Located& out);
    Rigid locateSpace(const std::string& space, const std::string& base, XrTime time);
    XrResult procAddr(const std::string& name);
    // The session's state as the app last polled it (it polls first), and xrRequestExitSession
    // with the state the events it brings leave.
    XrSessionState sessionState();
    XrSessionState requestExit();
    // Destroys everything in the app and waits for its end: its exit status (0: every
    // destruction succeeded).
    int finish();

private:
    std::string ask(const std::string& command);

    pid_t pid_ = -1;
    int to_ = -1;
    std::FILE* from_ = nullptr;
};

} // namespace handd::openxr::test
