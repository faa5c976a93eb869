// A small OpenXR runtime for the layer's tests: instance, system, a headless session with its
// lifecycle, reference spaces with known poses (VIEW moves with time), xrLocateSpace and the
// timespec conversions.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <string>

#include <openxr/openxr.h>
#define XR_USE_TIMESPEC 1
#include <openxr/openxr_platform.h>

#include "clients/openxr/loader_negotiation.hpp"
#include "tests/openxr/runtime/runtime_poses.hpp"

namespace {

using handd::openxr::test::Rigid;

constexpr XrSystemId kSystem = 1;

struct Space {
    XrReferenceSpaceType type;
    Rigid reference_from_space;
};

std::mutex g_mutex;
std::set<void*> g_handles; // every live instance, session and space
bool g_headless_enabled = false;

// The session lifecycle as a headless session has it: IDLE and READY at creation;
// xrBeginSession goes on to SYNCHRONIZED, VISIBLE and FOCUSED (nothing to display, nothing
// else to take the focus); xrRequestExitSession steps back down to STOPPING, and xrEndSession
// to IDLE and EXITING. Each state is the session's once its event is polled, as the spec has
// it; the events wait in one queue per instance, oldest first.
struct SessionLife {
    XrInstance instance;
    XrSessionState state = XR_SESSION_STATE_UNKNOWN;  // as last polled
    XrSessionState queued = XR_SESSION_STATE_UNKNOWN; // the newest state queued
};
std::map<XrSession, SessionLife> g_sessions;
std::deque<XrEventDataSessionStateChanged> g_events;

// Queues the change of `session` to `state` (the caller holds g_mutex).
void queueState(XrSession session, XrSessionState state) {
    SessionLife& life = g_sessions.at(session);
    XrEventDataSessionStateChanged e{};
    e.type = XR_TYPE_EVENT_DATA_SESSION_STATE_CHANGED;
    e.session = session;
    e.state = state;
    e.time = 1; // no time is read of these events
    life.queued = state;
    g_events.push_back(e);
}

template <typename H> bool live(H h) {
    std::lock_guard lock(g_mutex);
    return g_handles.count(reinterpret_cast<void*>(h)) != 0;
}
template <typename H> H remember(void* p) {
    std::lock_guard lock(g_mutex);
    g_handles.insert(p);
    return reinterpret_cast<H>(p);
}
void forget(void* p) {
    std::lock_guard lock(g_mutex);
    g_handles.erase(p);
}

const char* const kExtensions[] = {XR_KHR_CONVERT_TIMESPEC_TIME_EXTENSION_NAME,
                                   XR_MND_HEADLESS_EXTENSION_NAME};

XRAPI_ATTR XrResult XRAPI_CALL enumerateExtensions(const char* layer, std::uint32_t capacity,
                                                   std::uint32_t* count,
                                                   XrExtensionProperties* properties) {
    if (layer != nullptr)
        return XR_ERROR_API_LAYER_NOT_PRESENT;
    *count = 2;
    if (capacity == 0)
        return XR_SUCCESS;
    if (capacity < 2)
        return XR_ERROR_SIZE_INSUFFICIENT;
    for (int i = 0; i < 2; ++i) {
        std::strncpy(properties[i].extensionName, kExtensions[i], XR_MAX_EXTENSION_NAME_SIZE);
        properties[i].extensionVersion = 1;
    }
    return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL createInstance(const XrInstanceCreateInfo* info,
                                              XrInstance* instance) {
    // An extension this runtime lacks fails here, as a real runtime's would: the layer must
    // take its own out before calling down.
    g_headless_enabled = false;
    for (std::uint32_t i = 0; i < info->enabledExtensionCount; ++i) {
        const char* name = info->enabledExtensionNames[i];
        if (std::strcmp(name, kExtensions[0]) != 0 && std::strcmp(name, kExtensions[1]) != 0)
            return XR_ERROR_EXTENSION_NOT_PRESENT;
        g_headless_enabled |= std::strcmp(name, XR_MND_HEADLESS_EXTENSION_NAME) == 0;
    }
    *instance = remember<XrInstance>(new int(0));
    return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL destroyInstance(XrInstance instance) {
    if (!live(instance))
        return XR_ERROR_HANDLE_INVALID;
    forget(instance);
    delete reinterpret_cast<int*>(instance);
    return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL getInstanceProperties(XrInstance instance,
                                                     XrInstanceProperties* properties) {
    if (!live(instance))
        return XR_ERROR_HANDLE_INVALID;
    properties->runtimeVersion = XR_MAKE_VERSION(0, 1, 0);
    std::strncpy(properties->runtimeName, "handd test runtime", XR_MAX_RUNTIME_NAME_SIZE);
    return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL pollEvent(XrInstance instance, XrEventDataBuffer* buffer) {
    if (!live(instance))
        return XR_ERROR_HANDLE_INVALID;
    std::lock_guard lock(g_mutex);
    for (auto e = g_events.begin(); e != g_events.end(); ++e) {
        auto life = g_sessions.find(e->session);
        if (life == g_sessions.end() || life->second.instance != instance)
            continue;
        life->second.state = e->state;
        static_assert(sizeof(XrEventDataSessionStateChanged) <= sizeof(XrEventDataBuffer));
        std::memcpy(buffer, &*e, sizeof(*e));
        g_events.erase(e);
        return XR_SUCCESS;
    }
    return XR_EVENT_UNAVAILABLE;
}

XRAPI_ATTR XrResult XRAPI_CALL getSystem(XrInstance instance, const XrSystemGetInfo* info,
                                         XrSystemId* system) {
    if (!live(instance))
        return XR_ERROR_HANDLE_INVALID;
    if (info->formFactor != XR_FORM_FACTOR_HEAD_MOUNTED_DISPLAY)
        return XR_ERROR_FORM_FACTOR_UNSUPPORTED;
    *system = kSystem;
    return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL getSystemProperties(XrInstance instance, XrSystemId system,
                                                   XrSystemProperties* properties) {
    if (!live(instance))
        return XR_ERROR_HANDLE_INVALID;
    if (system != kSystem)
        return XR_ERROR_SYSTEM_INVALID;
    // A runtime ignores chained structures it does not know (it has no hand tracking).
    properties->systemId = kSystem;
    properties->vendorId = 0;
    std::strncpy(properties->systemName, "handd test system", XR_MAX_SYSTEM_NAME_SIZE);
    properties->graphicsProperties = {1, 1, 1};
    properties->trackingProperties = {XR_TRUE, XR_TRUE};
    return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL createSession(XrInstance instance, const XrSessionCreateInfo* info,
                                             XrSession* session) {
    if (!live(instance))
        return XR_ERROR_HANDLE_INVALID;
    if (info->systemId != kSystem)
        return XR_ERROR_SYSTEM_INVALID;
    if (!g_headless_enabled || info->next != nullptr)
        return XR_ERROR_GRAPHICS_DEVICE_INVALID; // headless only
    *session = remember<XrSession>(new int(1));
    std::lock_guard lock(g_mutex);
    g_sessions[*session] = SessionLife{instance};
    queueState(*session, XR_SESSION_STATE_IDLE);
    queueState(*session, XR_SESSION_STATE_READY);
    return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL destroySession(XrSession session) {
    if (!live(session))
        return XR_ERROR_HANDLE_INVALID;
    forget(session);
    std::lock_guard lock(g_mutex);
    g_sessions.erase(session);
    for (auto e = g_events.begin(); e != g_events.end();)
        e = e->session == session ? g_events.erase(e) : std::next(e);
    delete reinterpret_cast<int*>(session);
    return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL beginSession(XrSession session, const XrSessionBeginInfo* info) {
    if (!live(session))
        return XR_ERROR_HANDLE_INVALID;
    if (info == nullptr || info->type != XR_TYPE_SESSION_BEGIN_INFO)
        return XR_ERROR_VALIDATION_FAILURE;
    std::lock_guard lock(g_mutex);
    SessionLife& life = g_sessions.at(session);
    if (life.queued != XR_SESSION_STATE_READY)
        return life.queued > XR_SESSION_STATE_READY && life.queued < XR_SESSION_STATE_STOPPING
                   ? XR_ERROR_SESSION_RUNNING
                   : XR_ERROR_SESSION_NOT_READY;
    if (life.state != XR_SESSION_STATE_READY)
        return XR_ERROR_SESSION_NOT_READY; // READY not polled yet
    queueState(session, XR_SESSION_STATE_SYNCHRONIZED);
    queueState(session, XR_SESSION_STATE_VISIBLE);
    queueState(session, XR_SESSION_STATE_FOCUSED);
    return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL requestExitSession(XrSession session) {
    if (!live(session))
        return XR_ERROR_HANDLE_INVALID;
    std::lock_guard lock(g_mutex);
    SessionLife& life = g_sessions.at(session);
    if (life.queued <= XR_SESSION_STATE_READY || life.queued >= XR_SESSION_STATE_STOPPING)
        return XR_ERROR_SESSION_NOT_RUNNING;
    if (life.queued == XR_SESSION_STATE_FOCUSED)
        queueState(session, XR_SESSION_STATE_VISIBLE);
    if (life.queued == XR_SESSION_STATE_VISIBLE)
        queueState(session, XR_SESSION_STATE_SYNCHRONIZED);
    queueState(session, XR_SESSION_STATE_STOPPING);
    return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL endSession(XrSession session) {
    if (!live(session))
        return XR_ERROR_HANDLE_INVALID;
    std::lock_guard lock(g_mutex);
    SessionLife& life = g_sessions.at(session);
    if (life.state != XR_SESSION_STATE_STOPPING)
        return life.queued <= XR_SESSION_STATE_READY ? XR_ERROR_SESSION_NOT_RUNNING
                                                     : XR_ERROR_SESSION_NOT_STOPPING;
    queueState(session, XR_SESSION_STATE_IDLE);
    queueState(session, XR_SESSION_STATE_EXITING);
    return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL enumerateReferenceSpaces(XrSession session, std::uint32_t capacity,
                                                        std::uint32_t* count,
                                                        XrReferenceSpaceType* spaces) {
    if (!live(session))
        return XR_ERROR_HANDLE_INVALID;
    const XrReferenceSpaceType types[] = {
        XR_REFERENCE_SPACE_TYPE_VIEW, XR_REFERENCE_SPACE_TYPE_LOCAL, XR_REFERENCE_SPACE_TYPE_STAGE};
    *count = 3;
    if (capacity == 0)
        return XR_SUCCESS;
    if (capacity < 3)
        return XR_ERROR_SIZE_INSUFFICIENT;
    std::memcpy(spaces, types, sizeof(types));
    return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL createReferenceSpace(XrSession session,
                                                    const XrReferenceSpaceCreateInfo* info,
                                                    XrSpace* space) {
    if (!live(session))
        return XR_ERROR_HANDLE_INVALID;
    if (info->referenceSpaceType != XR_REFERENCE_SPACE_TYPE_VIEW &&
        info->referenceSpaceType != XR_REFERENCE_SPACE_TYPE_LOCAL &&
        info->referenceSpaceType != XR_REFERENCE_SPACE_TYPE_STAGE)
        return XR_ERROR_REFERENCE_SPACE_UNSUPPORTED;
    auto* s = new Space{info->referenceSpaceType,
                        handd::openxr::test::fromXr(info->poseInReferenceSpace)};
    *space = remember<XrSpace>(s);
    return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL destroySpace(XrSpace space) {
    if (!live(space))
        return XR_ERROR_HANDLE_INVALID;
    forget(space);
    delete reinterpret_cast<Space*>(space);
    return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL locateSpace(XrSpace space, XrSpace base, XrTime time,
                                           XrSpaceLocation* location) {
    if (!live(space) || !live(base))
        return XR_ERROR_HANDLE_INVALID;
    if (time <= 0)
        return XR_ERROR_TIME_INVALID;
    const auto* s = reinterpret_cast<const Space*>(space);
    const auto* b = reinterpret_cast<const Space*>(base);
    const Rigid stage_from_space =
        handd::openxr::test::stageFromReference(s->type, time).then(s->reference_from_space);
    const Rigid stage_from_base =
        handd::openxr::test::stageFromReference(b->type, time).then(b->reference_from_space);
    location->pose = handd::openxr::test::toXr(stage_from_base.inverse().then(stage_from_space));
    location->locationFlags =
        XR_SPACE_LOCATION_POSITION_VALID_BIT | XR_SPACE_LOCATION_ORIENTATION_VALID_BIT |
        XR_SPACE_LOCATION_POSITION_TRACKED_BIT | XR_SPACE_LOCATION_ORIENTATION_TRACKED_BIT;
    return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL timespecToTime(XrInstance instance, const timespec* ts,
                                              XrTime* time) {
    if (!live(instance))
        return XR_ERROR_HANDLE_INVALID;
    *time = static_cast<XrTime>(ts->tv_sec) * 1'000'000'000 + ts->tv_nsec +
            handd::openxr::test::kXrTimeFromMonotonicNs;
    return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL timeToTimespec(XrInstance instance, XrTime time, timespec* ts) {
    if (!live(instance))
        return XR_ERROR_HANDLE_INVALID;
    const std::int64_t ns = time - handd::openxr::test::kXrTimeFromMonotonicNs;
    if (ns < 0)
        return XR_ERROR_TIME_INVALID;
    ts->tv_sec = ns / 1'000'000'000;
    ts->tv_nsec = ns % 1'000'000'000;
    return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL resultToString(XrInstance, XrResult value, char* buffer) {
    std::snprintf(buffer, XR_MAX_RESULT_STRING_SIZE, "XrResult_%d", static_cast<int>(value));
    return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL structureTypeToString(XrInstance, XrStructureType value,
                                                     char* buffer) {
    std::snprintf(buffer, XR_MAX_STRUCTURE_NAME_SIZE, "XrStructureType_%d",
                  static_cast<int>(value));
    return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL getInstanceProcAddr(XrInstance, const char* name,
                                                   PFN_xrVoidFunction* function) {
    struct Entry {
        const char* name;
        PFN_xrVoidFunction f;
    };
#define HANDD_ENTRY(n, f)                                                                          \
    { n, reinterpret_cast<PFN_xrVoidFunction>(&f) }
    static const Entry entries[] = {
        HANDD_ENTRY("xrGetInstanceProcAddr", getInstanceProcAddr),
        HANDD_ENTRY("xrEnumerateInstanceExtensionProperties", enumerateExtensions),
        HANDD_ENTRY("xrCreateInstance", createInstance),
        HANDD_ENTRY("xrDestroyInstance", destroyInstance),
        HANDD_ENTRY("xrGetInstanceProperties", getInstanceProperties),
        HANDD_ENTRY("xrPollEvent", pollEvent),
        HANDD_ENTRY("xrGetSystem", getSystem),
        HANDD_ENTRY("xrGetSystemProperties", getSystemProperties),
        HANDD_ENTRY("xrCreateSession", createSession),
        HANDD_ENTRY("xrDestroySession", destroySession),
        HANDD_ENTRY("xrBeginSession", beginSession),
        HANDD_ENTRY("xrRequestExitSession", requestExitSession),
        HANDD_ENTRY("xrEndSession", endSession),
        HANDD_ENTRY("xrEnumerateReferenceSpaces", enumerateReferenceSpaces),
        HANDD_ENTRY("xrCreateReferenceSpace", createReferenceSpace),
        HANDD_ENTRY("xrDestroySpace", destroySpace),
        HANDD_ENTRY("xrLocateSpace", locateSpace),
        HANDD_ENTRY("xrConvertTimespecTimeToTimeKHR", timespecToTime),
        HANDD_ENTRY("xrConvertTimeToTimespecTimeKHR", timeToTimespec),
        HANDD_ENTRY("xrResultToString", resultToString),
        HANDD_ENTRY("xrStructureTypeToString", structureTypeToString),
    };
#undef HANDD_ENTRY
    for (const Entry& e : entries) {
        if (std::strcmp(e.name, name) == 0) {
            *function = e.f;
            return XR_SUCCESS;
        }
    }
    *function = nullptr;
    return XR_ERROR_FUNCTION_UNSUPPORTED;
}

} // namespace

extern "C" __attribute__((visibility("default"))) XrResult XRAPI_CALL
xrNegotiateLoaderRuntimeInterface(const XrNegotiateLoaderInfo* loader_info,
                                  XrNegotiateRuntimeRequest* request) {
    if (loader_info == nullptr || request == nullptr ||
        loader_info->structType != XR_LOADER_INTERFACE_STRUCT_LOADER_INFO ||
        request->structType != XR_LOADER_INTERFACE_STRUCT_RUNTIME_REQUEST ||
        request->structSize != sizeof(XrNegotiateRuntimeRequest))
        return XR_ERROR_INITIALIZATION_FAILED;
    request->runtimeInterfaceVersion = kLoaderInterfaceVersion;
    request->runtimeApiVersion = XR_CURRENT_API_VERSION;
    request->getInstanceProcAddr = &getInstanceProcAddr;
    return XR_SUCCESS;
}
