// The tests' OpenXR application, as an application is written: instance, system, a headless
// session, reference spaces and both hands' trackers, through the real loader.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include <openxr/openxr.h>

#include "tests/openxr/runtime/runtime_poses.hpp"

namespace handd::openxr::test {

// How many destructions failed in this process (the app's exit status says it).
int failedDestructions();

struct Located {
    bool active = false;
    std::array<XrHandJointLocationEXT, XR_HAND_JOINT_COUNT_EXT> joints{};
};

class XrApp {
public:
    // Creates the instance (XR_EXT_hand_tracking when `hands`, XR_MND_headless,
    // XR_KHR_convert_timespec_time), the system, a headless session, LOCAL, VIEW and STAGE
    // spaces and, with `hands`, a tracker per hand. Throws std::runtime_error on an error.
    // Without `convert` the application does not enable XR_KHR_convert_timespec_time (as
    // most do not) and xrTime() adds the test runtime's known epoch itself. With `begin` it
    // then runs the session as an application does: polls its events to READY, begins it and
    // polls on to FOCUSED; without, the session stays IDLE, its events unpolled.
    explicit XrApp(bool hands = true, bool convert = true, bool begin = true);
    ~XrApp();
    XrApp(const XrApp&) = delete;
    XrApp& operator=(const XrApp&) = delete;

    XrInstance instance() const { return instance_; }
    bool supportsHandTracking() const { return supports_hand_tracking_; }
    XrSpace local() const { return local_; }
    XrSpace view() const { return view_; }
    XrSpace stage() const { return stage_; }

    XrTime xrTime(std::int64_t monotonic_ns) const;
    XrTime now() const;
    // xrLocateHandJointsEXT for `hand` in `base` at `time`; the XrResult it returned.
    XrResult locate(XrHandEXT hand, XrSpace base, XrTime time, Located& out) const;
    // base_from_space at `time` (xrLocateSpace), in double.
    Rigid locateSpace(XrSpace space, XrSpace base, XrTime time) const;
    // xrGetInstanceProcAddr's result for `name`.
    XrResult procAddr(const char* name) const;
    // The session's state as last polled; polls every queued event first.
    XrSessionState sessionState();
    // xrRequestExitSession, then the events it brings (the session loses the focus on the way
    // to STOPPING): the state it leaves.
    XrSessionState requestExit();

private:
    void pollEvents();
    void pollUntil(XrSessionState state, const char* what);

    XrInstance instance_ = XR_NULL_HANDLE;
    XrSessionState state_ = XR_SESSION_STATE_UNKNOWN;
    XrSystemId system_ = XR_NULL_SYSTEM_ID;
    XrSession session_ = XR_NULL_HANDLE;
    XrSpace local_ = XR_NULL_HANDLE, view_ = XR_NULL_HANDLE, stage_ = XR_NULL_HANDLE;
    bool supports_hand_tracking_ = false;
    XrHandTrackerEXT trackers_[2] = {XR_NULL_HANDLE, XR_NULL_HANDLE};
    PFN_xrCreateHandTrackerEXT create_tracker_ = nullptr;
    PFN_xrDestroyHandTrackerEXT destroy_tracker_ = nullptr;
    PFN_xrLocateHandJointsEXT locate_joints_ = nullptr;
    void* timespec_to_time_ = nullptr;
};

} // namespace handd::openxr::test
