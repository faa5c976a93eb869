// XR_EXT_hand_tracking from handd's frames: system properties, sessions, trackers, joint locations.
#include <ctime>

#include "clients/openxr/joint_locations.hpp"
#include "clients/openxr/layer_state.hpp"

namespace handd::openxr {
namespace {

Tracker* findTracker(XrHandTrackerEXT handle) {
    Tracker* tracker = reinterpret_cast<Tracker*>(handle);
    std::shared_lock lock(layerState().mutex);
    return layerState().trackers.count(tracker) != 0 ? tracker : nullptr;
}

// The first structure of `type` in an output chain, and the one before it (to unlink it).
XrBaseOutStructure* findInChain(void* first, XrStructureType type, XrBaseOutStructure** before) {
    XrBaseOutStructure* previous = nullptr;
    for (auto* s = static_cast<XrBaseOutStructure*>(first); s != nullptr; s = s->next) {
        if (s->type == type) {
            if (before != nullptr)
                *before = previous;
            return s;
        }
        previous = s;
    }
    return nullptr;
}

std::int64_t monotonicNow() {
    timespec ts{};
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

} // namespace

XRAPI_ATTR XrResult XRAPI_CALL layerGetSystemProperties(XrInstance instance, XrSystemId system,
                                                        XrSystemProperties* properties) {
    Instance* state = findInstance(instance);
    if (state == nullptr)
        return XR_ERROR_HANDLE_INVALID;
    if (properties == nullptr)
        return XR_ERROR_VALIDATION_FAILURE;
    XrBaseOutStructure* before = nullptr;
    XrBaseOutStructure* hands =
        findInChain(properties->next, XR_TYPE_SYSTEM_HAND_TRACKING_PROPERTIES_EXT, &before);
    // Below the layer the extension is not enabled (unless the runtime has it): its structure
    // goes down only to a runtime that knows it.
    if (hands != nullptr && !state->runtime_hands) {
        if (before == nullptr)
            properties->next = hands->next;
        else
            before->next = hands->next;
    }
    const XrResult result = state->next.getSystemProperties(instance, system, properties);
    if (hands != nullptr && !state->runtime_hands) {
        if (before == nullptr)
            properties->next = hands;
        else
            before->next = hands;
    }
    // The hands may come later (handd started, a glove plugged in): supported whenever the
    // layer runs; a hand handd does not drive is inactive (docs/openxr.md).
    if (XR_SUCCEEDED(result) && hands != nullptr)
        reinterpret_cast<XrSystemHandTrackingPropertiesEXT*>(hands)->supportsHandTracking = XR_TRUE;
    return result;
}

XRAPI_ATTR XrResult XRAPI_CALL layerPollEvent(XrInstance instance, XrEventDataBuffer* event) {
    Instance* state = findInstance(instance);
    if (state == nullptr)
        return XR_ERROR_HANDLE_INVALID;
    const XrResult result = state->next.pollEvent(instance, event);
    if (result == XR_SUCCESS && event != nullptr &&
        event->type == XR_TYPE_EVENT_DATA_SESSION_STATE_CHANGED) {
        const auto* changed = reinterpret_cast<const XrEventDataSessionStateChanged*>(event);
        std::shared_lock lock(layerState().mutex);
        auto it = layerState().sessions.find(changed->session);
        if (it != layerState().sessions.end())
            it->second->state.store(changed->state, std::memory_order_relaxed);
    }
    return result;
}

XRAPI_ATTR XrResult XRAPI_CALL layerCreateSession(XrInstance instance,
                                                  const XrSessionCreateInfo* info,
                                                  XrSession* session) {
    Instance* state = findInstance(instance);
    if (state == nullptr)
        return XR_ERROR_HANDLE_INVALID;
    const XrResult result = state->next.createSession(instance, info, session);
    if (XR_SUCCEEDED(result)) {
        auto entry = std::make_unique<Session>();
        entry->instance = state;
        std::unique_lock lock(layerState().mutex);
        layerState().sessions[*session] = std::move(entry);
    }
    return result;
}

XRAPI_ATTR XrResult XRAPI_CALL layerDestroySession(XrSession session) {
    Instance* state = nullptr;
    {
        std::unique_lock lock(layerState().mutex);
        LayerState& s = layerState();
        auto it = s.sessions.find(session);
        if (it == s.sessions.end())
            return XR_ERROR_HANDLE_INVALID;
        state = it->second->instance;
        s.sessions.erase(it);
        // A session's hand trackers end with it (the runtime's objects below them too).
        for (auto t = s.trackers.begin(); t != s.trackers.end();) {
            if (t->second->session == session) {
                releaseTracker(*t->second);
                t = s.trackers.erase(t);
            } else {
                ++t;
            }
        }
    }
    return state->next.destroySession(session);
}

void releaseTracker(Tracker& tracker) {
    const NextDispatch& d = tracker.instance->next;
    if (tracker.runtime_tracker != XR_NULL_HANDLE)
        d.destroyHandTracker(tracker.runtime_tracker);
    if (tracker.stage != XR_NULL_HANDLE)
        d.destroySpace(tracker.stage);
}

XRAPI_ATTR XrResult XRAPI_CALL layerCreateHandTracker(XrSession session,
                                                      const XrHandTrackerCreateInfoEXT* info,
                                                      XrHandTrackerEXT* handle) {
    Instance* state = nullptr;
    const Session* session_state = nullptr;
    {
        std::shared_lock lock(layerState().mutex);
        auto it = layerState().sessions.find(session);
        if (it == layerState().sessions.end())
            return XR_ERROR_HANDLE_INVALID;
        state = it->second->instance;
        session_state = it->second.get();
    }
    if (info == nullptr || handle == nullptr || info->type != XR_TYPE_HAND_TRACKER_CREATE_INFO_EXT)
        return XR_ERROR_VALIDATION_FAILURE;
    if (info->hand != XR_HAND_LEFT_EXT && info->hand != XR_HAND_RIGHT_EXT)
        return XR_ERROR_VALIDATION_FAILURE;
    if (info->handJointSet != XR_HAND_JOINT_SET_DEFAULT_EXT)
        return XR_ERROR_FEATURE_UNSUPPORTED;
    auto tracker = std::make_unique<Tracker>();
    tracker->instance = state;
    tracker->session = session;
    tracker->session_state = session_state;
    tracker->hand = info->hand;
    // The stage is where world_from_stage places handd's scene; a runtime without one gives
    // its LOCAL space instead (docs/openxr.md).
    auto space = xrStruct<XrReferenceSpaceCreateInfo>(XR_TYPE_REFERENCE_SPACE_CREATE_INFO);
    space.referenceSpaceType = XR_REFERENCE_SPACE_TYPE_STAGE;
    space.poseInReferenceSpace.orientation.w = 1.0f;
    XrResult result = state->next.createReferenceSpace(session, &space, &tracker->stage);
    if (result == XR_ERROR_REFERENCE_SPACE_UNSUPPORTED) {
        space.referenceSpaceType = XR_REFERENCE_SPACE_TYPE_LOCAL;
        result = state->next.createReferenceSpace(session, &space, &tracker->stage);
    }
    if (XR_FAILED(result))
        return result;
    if (state->next.createHandTracker != nullptr &&
        XR_FAILED(state->next.createHandTracker(session, info, &tracker->runtime_tracker)))
        tracker->runtime_tracker = XR_NULL_HANDLE;
    *handle = reinterpret_cast<XrHandTrackerEXT>(tracker.get());
    std::unique_lock lock(layerState().mutex);
    Tracker* key = tracker.get();
    layerState().trackers[key] = std::move(tracker);
    return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL layerDestroyHandTracker(XrHandTrackerEXT handle) {
    std::unique_ptr<Tracker> tracker;
    {
        std::unique_lock lock(layerState().mutex);
        auto it = layerState().trackers.find(reinterpret_cast<Tracker*>(handle));
        if (it == layerState().trackers.end())
            return XR_ERROR_HANDLE_INVALID;
        tracker = std::move(it->second);
        layerState().trackers.erase(it);
    }
    releaseTracker(*tracker);
    return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL layerLocateHandJoints(XrHandTrackerEXT handle,
                                                     const XrHandJointsLocateInfoEXT* info,
                                                     XrHandJointLocationsEXT* locations) {
    Tracker* tracker = findTracker(handle);
    if (tracker == nullptr)
        return XR_ERROR_HANDLE_INVALID;
    if (info == nullptr || locations == nullptr ||
        info->type != XR_TYPE_HAND_JOINTS_LOCATE_INFO_EXT ||
        locations->type != XR_TYPE_HAND_JOINT_LOCATIONS_EXT ||
        locations->jointCount != XR_HAND_JOINT_COUNT_EXT || locations->jointLocations == nullptr)
        return XR_ERROR_VALIDATION_FAILURE;
    if (info->time <= 0)
        return XR_ERROR_TIME_INVALID;
    auto* velocities = reinterpret_cast<XrHandJointVelocitiesEXT*>(
        findInChain(locations->next, XR_TYPE_HAND_JOINT_VELOCITIES_EXT, nullptr));
    if (velocities != nullptr && (velocities->jointCount != XR_HAND_JOINT_COUNT_EXT ||
                                  velocities->jointVelocities == nullptr))
        return XR_ERROR_VALIDATION_FAILURE;
    Instance& instance = *tracker->instance;
    const Side side = tracker->hand == XR_HAND_LEFT_EXT ? Side::Left : Side::Right;
    // A hand handd does not drive is the runtime's, when it tracks hands itself.
    if (tracker->runtime_tracker != XR_NULL_HANDLE && !instance.store.drives(side))
        return instance.next.locateHandJoints(tracker->runtime_tracker, info, locations);

    const std::int64_t now_ns = monotonicNow();
    std::int64_t t_ns = now_ns;
    if (instance.next.convertTimeToTimespec != nullptr) {
        timespec ts{};
        const XrResult r = instance.next.convertTimeToTimespec(instance.handle, info->time, &ts);
        if (XR_FAILED(r))
            return r;
        t_ns = static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
    }
    HandSample sample;
    const Pick pick = instance.store.sampleAt(side, t_ns, sample);
    HandHealth health = handHealth(sample, pick, t_ns, now_ns, instance.config);
    // An application without the input focus gets no hand, as from a runtime's own tracker.
    if (tracker->session_state->state.load(std::memory_order_relaxed) != XR_SESSION_STATE_FOCUSED)
        health = HandHealth{};
    // The base space is located whether or not the hand is active: the runtime's check of
    // baseSpace is the only one, and an invalid handle must fail the same way either way.
    BaseFromStage base;
    auto location = xrStruct<XrSpaceLocation>(XR_TYPE_SPACE_LOCATION);
    const XrResult r =
        instance.next.locateSpace(tracker->stage, info->baseSpace, info->time, &location);
    if (XR_FAILED(r))
        return r;
    base.pose = location.pose;
    base.flags = location.locationFlags;
    writeJointLocations(sample, health, base, instance.config, *locations, velocities);
    return XR_SUCCESS;
}

} // namespace handd::openxr
