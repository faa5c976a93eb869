// The layer's instance: creation (its extensions taken out of the runtime's list), lookup, end.
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "clients/openxr/layer_state.hpp"

namespace handd::openxr {
namespace {

// What the layer adds to the runtime's extensions (also in the manifests' instance_extensions,
// which the loader reads).
const XrExtensionProperties kLayerExtensions[] = {
    {XR_TYPE_EXTENSION_PROPERTIES, nullptr, XR_EXT_HAND_TRACKING_EXTENSION_NAME,
     XR_EXT_hand_tracking_SPEC_VERSION},
};

template <typename F>
F nextFunction(PFN_xrGetInstanceProcAddr gipa, XrInstance instance, const char* name) {
    PFN_xrVoidFunction f = nullptr;
    if (XR_FAILED(gipa(instance, name, &f)))
        return nullptr;
    return reinterpret_cast<F>(f);
}

// The extensions below the layer (the runtime's, and the layers' under it).
std::vector<std::string> extensionsBelow(PFN_xrGetInstanceProcAddr gipa) {
    auto enumerate = nextFunction<PFN_xrEnumerateInstanceExtensionProperties>(
        gipa, XR_NULL_HANDLE, "xrEnumerateInstanceExtensionProperties");
    std::vector<std::string> names;
    std::uint32_t count = 0;
    if (enumerate == nullptr || XR_FAILED(enumerate(nullptr, 0, &count, nullptr)))
        return names;
    std::vector<XrExtensionProperties> properties(
        count, xrStruct<XrExtensionProperties>(XR_TYPE_EXTENSION_PROPERTIES));
    if (XR_FAILED(enumerate(nullptr, count, &count, properties.data())))
        return names;
    for (std::uint32_t i = 0; i < count; ++i)
        names.emplace_back(properties[i].extensionName);
    return names;
}

bool contains(const std::vector<std::string>& names, const char* name) {
    for (const std::string& n : names)
        if (n == name)
            return true;
    return false;
}

XRAPI_ATTR XrResult XRAPI_CALL layerDestroyInstance(XrInstance instance) {
    std::unique_ptr<Instance> gone;
    {
        std::unique_lock lock(layerState().mutex);
        LayerState& state = layerState();
        auto it = state.instances.find(instance);
        if (it == state.instances.end())
            return XR_ERROR_HANDLE_INVALID;
        gone = std::move(it->second);
        state.instances.erase(it);
        for (auto s = state.sessions.begin(); s != state.sessions.end();)
            s = s->second->instance == gone.get() ? state.sessions.erase(s) : std::next(s);
        // The runtime destroys the trackers' children with the instance.
        for (auto t = state.trackers.begin(); t != state.trackers.end();)
            t = t->second->instance == gone.get() ? state.trackers.erase(t) : std::next(t);
    }
    gone->reader.reset(); // joins the reader thread before the store goes
    return gone->next.destroyInstance(instance);
}

XRAPI_ATTR XrResult XRAPI_CALL
layerEnumerateInstanceExtensionProperties(const char* layer_name, std::uint32_t capacity,
                                          std::uint32_t* count, XrExtensionProperties* properties) {
    if (count == nullptr)
        return XR_ERROR_VALIDATION_FAILURE;
    const std::uint32_t n = sizeof(kLayerExtensions) / sizeof(kLayerExtensions[0]);
    if (layer_name == nullptr || std::strcmp(layer_name, kLayerName) != 0)
        return XR_ERROR_API_LAYER_NOT_PRESENT; // the loader asks the others itself
    *count = n;
    if (capacity == 0)
        return XR_SUCCESS;
    if (capacity < n)
        return XR_ERROR_SIZE_INSUFFICIENT;
    for (std::uint32_t i = 0; i < n; ++i) {
        properties[i].next = nullptr;
        std::memcpy(properties[i].extensionName, kLayerExtensions[i].extensionName,
                    sizeof(properties[i].extensionName));
        properties[i].extensionVersion = kLayerExtensions[i].extensionVersion;
    }
    return XR_SUCCESS;
}

void loadDispatch(Instance& instance) {
    NextDispatch& d = instance.next;
    const XrInstance h = instance.handle;
    d.destroyInstance =
        nextFunction<PFN_xrDestroyInstance>(d.getInstanceProcAddr, h, "xrDestroyInstance");
    d.getSystemProperties =
        nextFunction<PFN_xrGetSystemProperties>(d.getInstanceProcAddr, h, "xrGetSystemProperties");
    d.pollEvent = nextFunction<PFN_xrPollEvent>(d.getInstanceProcAddr, h, "xrPollEvent");
    d.createSession =
        nextFunction<PFN_xrCreateSession>(d.getInstanceProcAddr, h, "xrCreateSession");
    d.destroySession =
        nextFunction<PFN_xrDestroySession>(d.getInstanceProcAddr, h, "xrDestroySession");
    d.createReferenceSpace = nextFunction<PFN_xrCreateReferenceSpace>(d.getInstanceProcAddr, h,
                                                                      "xrCreateReferenceSpace");
    d.destroySpace = nextFunction<PFN_xrDestroySpace>(d.getInstanceProcAddr, h, "xrDestroySpace");
    d.locateSpace = nextFunction<PFN_xrLocateSpace>(d.getInstanceProcAddr, h, "xrLocateSpace");
}

} // namespace

LayerState& layerState() {
    static LayerState state;
    return state;
}

Instance* findInstance(XrInstance instance) {
    std::shared_lock lock(layerState().mutex);
    auto it = layerState().instances.find(instance);
    return it == layerState().instances.end() ? nullptr : it->second.get();
}

XrResult XRAPI_CALL layerCreateApiLayerInstance(const XrInstanceCreateInfo* info,
                                                const XrApiLayerCreateInfo* layer_info,
                                                XrInstance* instance) {
    if (info == nullptr || layer_info == nullptr || layer_info->nextInfo == nullptr ||
        instance == nullptr || std::strcmp(layer_info->nextInfo->layerName, kLayerName) != 0)
        return XR_ERROR_INITIALIZATION_FAILED;
    const XrApiLayerNextInfo& next_info = *layer_info->nextInfo;
    auto state = std::make_unique<Instance>();
    state->next.getInstanceProcAddr = next_info.nextGetInstanceProcAddr;

    // The application's extensions, less those the layer provides and the runtime lacks; plus
    // the time conversion the layer needs, when the runtime has it.
    const std::vector<std::string> below = extensionsBelow(next_info.nextGetInstanceProcAddr);
    std::vector<const char*> extensions;
    bool has_convert = false;
    for (std::uint32_t i = 0; i < info->enabledExtensionCount; ++i) {
        const char* name = info->enabledExtensionNames[i];
        if (std::strcmp(name, XR_EXT_HAND_TRACKING_EXTENSION_NAME) == 0) {
            state->hands_enabled = true;
            state->runtime_hands = contains(below, name);
            if (!state->runtime_hands)
                continue;
        }
        has_convert |= std::strcmp(name, XR_KHR_CONVERT_TIMESPEC_TIME_EXTENSION_NAME) == 0;
        extensions.push_back(name);
    }
    if (state->hands_enabled && !has_convert &&
        contains(below, XR_KHR_CONVERT_TIMESPEC_TIME_EXTENSION_NAME)) {
        extensions.push_back(XR_KHR_CONVERT_TIMESPEC_TIME_EXTENSION_NAME);
        has_convert = true;
    }
    XrInstanceCreateInfo down = *info;
    down.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
    down.enabledExtensionNames = extensions.data();
    XrApiLayerCreateInfo down_layer = *layer_info;
    down_layer.nextInfo = next_info.next;
    const XrResult result = next_info.nextCreateApiLayerInstance(&down, &down_layer, instance);
    if (XR_FAILED(result))
        return result;

    state->handle = *instance;
    loadDispatch(*state);
    if (state->hands_enabled) {
        NextDispatch& d = state->next;
        if (has_convert)
            d.convertTimeToTimespec = nextFunction<PFN_xrConvertTimeToTimespecTimeKHR>(
                d.getInstanceProcAddr, *instance, "xrConvertTimeToTimespecTimeKHR");
        else
            std::fprintf(stderr,
                         "%s: the runtime has no %s: hands are located at the newest "
                         "frame, whatever the time asked\n",
                         kLayerName, XR_KHR_CONVERT_TIMESPEC_TIME_EXTENSION_NAME);
        if (state->runtime_hands) {
            d.createHandTracker = nextFunction<PFN_xrCreateHandTrackerEXT>(
                d.getInstanceProcAddr, *instance, "xrCreateHandTrackerEXT");
            d.destroyHandTracker = nextFunction<PFN_xrDestroyHandTrackerEXT>(
                d.getInstanceProcAddr, *instance, "xrDestroyHandTrackerEXT");
            d.locateHandJoints = nextFunction<PFN_xrLocateHandJointsEXT>(
                d.getInstanceProcAddr, *instance, "xrLocateHandJointsEXT");
        }
        const std::string path = layerConfigPath();
        try {
            state->config = loadLayerConfig(path);
            state->reader = std::make_unique<FrameReader>(state->config.endpoint, state->store);
        } catch (const LayerConfigError& e) {
            std::fprintf(stderr, "%s: %s; handd's hands stay inactive\n", kLayerName, e.what());
        }
    }
    std::unique_lock lock(layerState().mutex);
    layerState().instances[*instance] = std::move(state);
    return XR_SUCCESS;
}

XRAPI_ATTR XrResult XRAPI_CALL layerGetInstanceProcAddr(XrInstance instance, const char* name,
                                                        PFN_xrVoidFunction* function) {
    if (name == nullptr || function == nullptr)
        return XR_ERROR_VALIDATION_FAILURE;
    const std::string n(name);
    auto give = [function](auto f) {
        *function = reinterpret_cast<PFN_xrVoidFunction>(f);
        return XR_SUCCESS;
    };
    if (n == "xrGetInstanceProcAddr")
        return give(&layerGetInstanceProcAddr);
    if (n == "xrEnumerateInstanceExtensionProperties" && instance == XR_NULL_HANDLE)
        return give(&layerEnumerateInstanceExtensionProperties);
    Instance* state = findInstance(instance);
    if (state == nullptr) {
        *function = nullptr;
        return instance == XR_NULL_HANDLE ? XR_ERROR_FUNCTION_UNSUPPORTED : XR_ERROR_HANDLE_INVALID;
    }
    if (n == "xrDestroyInstance")
        return give(&layerDestroyInstance);
    if (state->hands_enabled) {
        if (n == "xrGetSystemProperties")
            return give(&layerGetSystemProperties);
        if (n == "xrPollEvent")
            return give(&layerPollEvent);
        if (n == "xrCreateSession")
            return give(&layerCreateSession);
        if (n == "xrDestroySession")
            return give(&layerDestroySession);
        if (n == "xrCreateHandTrackerEXT")
            return give(&layerCreateHandTracker);
        if (n == "xrDestroyHandTrackerEXT")
            return give(&layerDestroyHandTracker);
        if (n == "xrLocateHandJointsEXT")
            return give(&layerLocateHandJoints);
    }
    return state->next.getInstanceProcAddr(instance, name, function);
}

} // namespace handd::openxr
