// The layer's bookkeeping: each instance's next functions and reader, sessions, hand trackers.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <shared_mutex>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include <openxr/openxr.h>
// XR_KHR_convert_timespec_time's prototypes need struct timespec and XR_USE_TIMESPEC.
#include <time.h>
#define XR_USE_TIMESPEC 1
#include <openxr/openxr_platform.h>

#include "clients/openxr/frame_reader.hpp"
#include "clients/openxr/layer_config.hpp"
#include "clients/openxr/loader_negotiation.hpp"

namespace handd::openxr {

inline constexpr const char* kLayerName = "XR_APILAYER_handd_hand_tracking";

// An OpenXR structure zeroed but for its type.
template <typename T> T xrStruct(XrStructureType type) {
    T s{};
    s.type = type;
    return s;
}

// The functions below this layer (the next layer's, or the runtime's) the layer calls.
struct NextDispatch {
    PFN_xrGetInstanceProcAddr getInstanceProcAddr = nullptr;
    PFN_xrDestroyInstance destroyInstance = nullptr;
    PFN_xrGetSystemProperties getSystemProperties = nullptr;
    PFN_xrPollEvent pollEvent = nullptr;
    PFN_xrCreateSession createSession = nullptr;
    PFN_xrDestroySession destroySession = nullptr;
    PFN_xrCreateReferenceSpace createReferenceSpace = nullptr;
    PFN_xrDestroySpace destroySpace = nullptr;
    PFN_xrLocateSpace locateSpace = nullptr;
    PFN_xrConvertTimeToTimespecTimeKHR convertTimeToTimespec = nullptr; // null: not enabled
    // The runtime's own hand tracking, when it has it and the application enabled it.
    PFN_xrCreateHandTrackerEXT createHandTracker = nullptr;
    PFN_xrDestroyHandTrackerEXT destroyHandTracker = nullptr;
    PFN_xrLocateHandJointsEXT locateHandJoints = nullptr;
};

struct Instance {
    XrInstance handle = XR_NULL_HANDLE;
    NextDispatch next;
    bool hands_enabled = false; // the application enabled XR_EXT_hand_tracking
    bool runtime_hands = false; // and the runtime has it too
    LayerConfig config;
    HandStore store;
    std::unique_ptr<FrameReader> reader; // null: hands not enabled, or the config is wrong
};

// A session, and its state as the application last polled it (xrPollEvent's
// XrEventDataSessionStateChanged): the hands are located only while it is FOCUSED, for an
// application that lost the input focus gets none (XrHandJointLocationsEXT::isActive).
struct Session {
    Instance* instance = nullptr;
    std::atomic<XrSessionState> state{XR_SESSION_STATE_IDLE}; // what xrCreateSession leaves
};

struct Tracker {
    Instance* instance = nullptr;
    XrSession session = XR_NULL_HANDLE;
    const Session* session_state = nullptr; // outlives the tracker (xrDestroySession ends both)
    XrHandEXT hand = XR_HAND_LEFT_EXT;
    XrSpace stage = XR_NULL_HANDLE;                    // the layer's reference space
    XrHandTrackerEXT runtime_tracker = XR_NULL_HANDLE; // the runtime's own, if any
};

// Every live instance, session and tracker. Created and destroyed rarely; looked up on every
// call the layer intercepts (a shared lock).
struct LayerState {
    std::shared_mutex mutex;
    std::unordered_map<XrInstance, std::unique_ptr<Instance>> instances;
    std::unordered_map<XrSession, std::unique_ptr<Session>> sessions;
    std::unordered_map<Tracker*, std::unique_ptr<Tracker>> trackers;
};
LayerState& layerState();

Instance* findInstance(XrInstance instance);

// The layer's entry points, in the order the loader meets them.
XRAPI_ATTR XrResult XRAPI_CALL layerGetInstanceProcAddr(XrInstance instance, const char* name,
                                                        PFN_xrVoidFunction* function);
XrResult XRAPI_CALL layerCreateApiLayerInstance(const XrInstanceCreateInfo* info,
                                                const XrApiLayerCreateInfo* layer_info,
                                                XrInstance* instance);

// Intercepts that hand_tracker.cpp implements.
XRAPI_ATTR XrResult XRAPI_CALL layerGetSystemProperties(XrInstance instance, XrSystemId system,
                                                        XrSystemProperties* properties);
XRAPI_ATTR XrResult XRAPI_CALL layerPollEvent(XrInstance instance, XrEventDataBuffer* event);
XRAPI_ATTR XrResult XRAPI_CALL layerCreateSession(XrInstance instance,
                                                  const XrSessionCreateInfo* info,
                                                  XrSession* session);
XRAPI_ATTR XrResult XRAPI_CALL layerDestroySession(XrSession session);
XRAPI_ATTR XrResult XRAPI_CALL layerCreateHandTracker(XrSession session,
                                                      const XrHandTrackerCreateInfoEXT* info,
                                                      XrHandTrackerEXT* tracker);
XRAPI_ATTR XrResult XRAPI_CALL layerDestroyHandTracker(XrHandTrackerEXT tracker);
XRAPI_ATTR XrResult XRAPI_CALL layerLocateHandJoints(XrHandTrackerEXT tracker,
                                                     const XrHandJointsLocateInfoEXT* info,
                                                     XrHandJointLocationsEXT* locations);
// Destroys a tracker's runtime objects (the caller holds the state's lock and erases it).
void releaseTracker(Tracker& tracker);

} // namespace handd::openxr
