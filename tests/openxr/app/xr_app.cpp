// The tests' OpenXR application, as an application is written: instance, system, a headless
// session, reference spaces and both hands' trackers, through the real loader.
#include "tests/openxr/app/xr_app.hpp"

#include <cstdio>
#include <ctime>
#include <stdexcept>
#include <vector>

#define XR_USE_TIMESPEC 1
#include <openxr/openxr_platform.h>

namespace handd::openxr::test {
namespace {

template <typename T> T xrStruct(XrStructureType type) {
    T s{};
    s.type = type;
    return s;
}

void check(XrResult result, const char* what) {
    if (XR_FAILED(result))
        throw std::runtime_error(std::string(what) + ": XrResult " + std::to_string(result));
}

// A destruction that failed: said on stderr, and counted for the exit status.
int g_failed_destructions = 0;
void checkDestroyed(XrResult result, const char* what) {
    if (XR_FAILED(result)) {
        std::fprintf(stderr, "%s: XrResult %d\n", what, static_cast<int>(result));
        ++g_failed_destructions;
    }
}

XrSpace referenceSpace(XrSession session, XrReferenceSpaceType type) {
    auto info = xrStruct<XrReferenceSpaceCreateInfo>(XR_TYPE_REFERENCE_SPACE_CREATE_INFO);
    info.referenceSpaceType = type;
    info.poseInReferenceSpace.orientation.w = 1.0f;
    XrSpace space = XR_NULL_HANDLE;
    check(xrCreateReferenceSpace(session, &info, &space), "xrCreateReferenceSpace");
    return space;
}

} // namespace

int failedDestructions() {
    return g_failed_destructions;
}

XrApp::XrApp(bool hands, bool convert, bool begin) {
    std::vector<const char*> extensions = {XR_MND_HEADLESS_EXTENSION_NAME};
    if (convert)
        extensions.push_back(XR_KHR_CONVERT_TIMESPEC_TIME_EXTENSION_NAME);
    if (hands)
        extensions.push_back(XR_EXT_HAND_TRACKING_EXTENSION_NAME);
    auto create = xrStruct<XrInstanceCreateInfo>(XR_TYPE_INSTANCE_CREATE_INFO);
    std::snprintf(create.applicationInfo.applicationName, XR_MAX_APPLICATION_NAME_SIZE,
                  "handd layer test");
    create.applicationInfo.apiVersion = XR_CURRENT_API_VERSION;
    create.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
    create.enabledExtensionNames = extensions.data();
    check(xrCreateInstance(&create, &instance_), "xrCreateInstance");

    auto get = xrStruct<XrSystemGetInfo>(XR_TYPE_SYSTEM_GET_INFO);
    get.formFactor = XR_FORM_FACTOR_HEAD_MOUNTED_DISPLAY;
    check(xrGetSystem(instance_, &get, &system_), "xrGetSystem");
    auto properties = xrStruct<XrSystemProperties>(XR_TYPE_SYSTEM_PROPERTIES);
    auto hand_properties =
        xrStruct<XrSystemHandTrackingPropertiesEXT>(XR_TYPE_SYSTEM_HAND_TRACKING_PROPERTIES_EXT);
    if (hands)
        properties.next = &hand_properties;
    check(xrGetSystemProperties(instance_, system_, &properties), "xrGetSystemProperties");
    supports_hand_tracking_ = hand_properties.supportsHandTracking == XR_TRUE;

    auto session = xrStruct<XrSessionCreateInfo>(XR_TYPE_SESSION_CREATE_INFO);
    session.systemId = system_;
    check(xrCreateSession(instance_, &session, &session_), "xrCreateSession");
    if (begin) {
        pollUntil(XR_SESSION_STATE_READY, "READY");
        auto begin_info = xrStruct<XrSessionBeginInfo>(XR_TYPE_SESSION_BEGIN_INFO);
        begin_info.primaryViewConfigurationType = XR_VIEW_CONFIGURATION_TYPE_PRIMARY_STEREO;
        check(xrBeginSession(session_, &begin_info), "xrBeginSession");
        pollUntil(XR_SESSION_STATE_FOCUSED, "FOCUSED");
    }
    local_ = referenceSpace(session_, XR_REFERENCE_SPACE_TYPE_LOCAL);
    view_ = referenceSpace(session_, XR_REFERENCE_SPACE_TYPE_VIEW);
    stage_ = referenceSpace(session_, XR_REFERENCE_SPACE_TYPE_STAGE);
    if (convert)
        check(xrGetInstanceProcAddr(instance_, "xrConvertTimespecTimeToTimeKHR",
                                    reinterpret_cast<PFN_xrVoidFunction*>(&timespec_to_time_)),
              "xrConvertTimespecTimeToTimeKHR");
    if (!hands)
        return;
    check(xrGetInstanceProcAddr(instance_, "xrCreateHandTrackerEXT",
                                reinterpret_cast<PFN_xrVoidFunction*>(&create_tracker_)),
          "xrGetInstanceProcAddr(xrCreateHandTrackerEXT)");
    check(xrGetInstanceProcAddr(instance_, "xrDestroyHandTrackerEXT",
                                reinterpret_cast<PFN_xrVoidFunction*>(&destroy_tracker_)),
          "xrGetInstanceProcAddr(xrDestroyHandTrackerEXT)");
    check(xrGetInstanceProcAddr(instance_, "xrLocateHandJointsEXT",
                                reinterpret_cast<PFN_xrVoidFunction*>(&locate_joints_)),
          "xrGetInstanceProcAddr(xrLocateHandJointsEXT)");
    for (XrHandEXT hand : {XR_HAND_LEFT_EXT, XR_HAND_RIGHT_EXT}) {
        auto info = xrStruct<XrHandTrackerCreateInfoEXT>(XR_TYPE_HAND_TRACKER_CREATE_INFO_EXT);
        info.hand = hand;
        info.handJointSet = XR_HAND_JOINT_SET_DEFAULT_EXT;
        check(create_tracker_(session_, &info, &trackers_[hand == XR_HAND_LEFT_EXT ? 0 : 1]),
              "xrCreateHandTrackerEXT");
    }
}

XrApp::~XrApp() {
    for (XrHandTrackerEXT t : trackers_) {
        if (t != XR_NULL_HANDLE) {
            checkDestroyed(destroy_tracker_(t), "xrDestroyHandTrackerEXT");
        }
    }
    for (XrSpace s : {local_, view_, stage_}) {
        if (s != XR_NULL_HANDLE) {
            checkDestroyed(xrDestroySpace(s), "xrDestroySpace");
        }
    }
    if (session_ != XR_NULL_HANDLE) {
        // A running session ends as an application ends it: exit requested, then ended at
        // STOPPING.
        pollEvents();
        if (state_ > XR_SESSION_STATE_READY && state_ < XR_SESSION_STATE_STOPPING)
            checkDestroyed(xrRequestExitSession(session_), "xrRequestExitSession");
        pollEvents();
        if (state_ == XR_SESSION_STATE_STOPPING) {
            checkDestroyed(xrEndSession(session_), "xrEndSession");
            pollEvents();
        }
        checkDestroyed(xrDestroySession(session_), "xrDestroySession");
    }
    if (instance_ != XR_NULL_HANDLE) {
        checkDestroyed(xrDestroyInstance(instance_), "xrDestroyInstance");
    }
}

XrTime XrApp::xrTime(std::int64_t monotonic_ns) const {
    if (timespec_to_time_ == nullptr)
        return monotonic_ns + kXrTimeFromMonotonicNs;
    timespec ts{};
    ts.tv_sec = monotonic_ns / 1'000'000'000;
    ts.tv_nsec = monotonic_ns % 1'000'000'000;
    XrTime time = 0;
    check(reinterpret_cast<PFN_xrConvertTimespecTimeToTimeKHR>(timespec_to_time_)(instance_, &ts,
                                                                                  &time),
          "xrConvertTimespecTimeToTimeKHR");
    return time;
}

XrTime XrApp::now() const {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return xrTime(static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec);
}

XrResult XrApp::locate(XrHandEXT hand, XrSpace base, XrTime time, Located& out) const {
    auto info = xrStruct<XrHandJointsLocateInfoEXT>(XR_TYPE_HAND_JOINTS_LOCATE_INFO_EXT);
    info.baseSpace = base;
    info.time = time;
    auto locations = xrStruct<XrHandJointLocationsEXT>(XR_TYPE_HAND_JOINT_LOCATIONS_EXT);
    locations.jointCount = XR_HAND_JOINT_COUNT_EXT;
    locations.jointLocations = out.joints.data();
    const XrResult result =
        locate_joints_(trackers_[hand == XR_HAND_LEFT_EXT ? 0 : 1], &info, &locations);
    out.active = locations.isActive == XR_TRUE;
    return result;
}

Rigid XrApp::locateSpace(XrSpace space, XrSpace base, XrTime time) const {
    auto location = xrStruct<XrSpaceLocation>(XR_TYPE_SPACE_LOCATION);
    check(xrLocateSpace(space, base, time, &location), "xrLocateSpace");
    return fromXr(location.pose);
}

void XrApp::pollEvents() {
    for (;;) {
        auto event = xrStruct<XrEventDataBuffer>(XR_TYPE_EVENT_DATA_BUFFER);
        const XrResult r = xrPollEvent(instance_, &event);
        check(r, "xrPollEvent");
        if (r == XR_EVENT_UNAVAILABLE)
            return;
        if (event.type == XR_TYPE_EVENT_DATA_SESSION_STATE_CHANGED) {
            const auto& changed = reinterpret_cast<const XrEventDataSessionStateChanged&>(event);
            if (changed.session == session_)
                state_ = changed.state;
        }
    }
}

// The test runtime queues a session's events at once: they are all there to poll.
void XrApp::pollUntil(XrSessionState state, const char* what) {
    pollEvents();
    if (state_ != state)
        throw std::runtime_error(std::string("the session is not ") + what + ": state " +
                                 std::to_string(state_));
}

XrSessionState XrApp::sessionState() {
    pollEvents();
    return state_;
}

XrSessionState XrApp::requestExit() {
    check(xrRequestExitSession(session_), "xrRequestExitSession");
    pollEvents();
    return state_;
}

XrResult XrApp::procAddr(const char* name) const {
    PFN_xrVoidFunction f = nullptr;
    return xrGetInstanceProcAddr(instance_, name, &f);
}

} // namespace handd::openxr::test
