// The loader-layer-runtime negotiation of the OpenXR loader (Debian 12 ships no
// loader_interfaces.h).
#pragma once

// The layouts below follow the OpenXR loader specification ("API Layer Interface" and
// "Runtime Interface" of the loader document, interface version 1); the loader passes these
// structures by pointer, so their member order and types are the contract.
#include <cstddef>
#include <cstdint>

#include <openxr/openxr.h>

extern "C" {

enum XrLoaderInterfaceStructs {
    XR_LOADER_INTERFACE_STRUCT_UNINTIALIZED = 0,
    XR_LOADER_INTERFACE_STRUCT_LOADER_INFO = 1,
    XR_LOADER_INTERFACE_STRUCT_API_LAYER_REQUEST = 2,
    XR_LOADER_INTERFACE_STRUCT_RUNTIME_REQUEST = 3,
    XR_LOADER_INTERFACE_STRUCT_API_LAYER_CREATE_INFO = 4,
    XR_LOADER_INTERFACE_STRUCT_API_LAYER_NEXT_INFO = 5,
};

inline constexpr std::uint32_t kLoaderInterfaceVersion = 1; // XR_CURRENT_LOADER_*_VERSION
inline constexpr std::uint32_t kLoaderInfoStructVersion = 1;
inline constexpr std::uint32_t kApiLayerInfoStructVersion = 1;
inline constexpr std::uint32_t kRuntimeInfoStructVersion = 1;
inline constexpr std::uint32_t kApiLayerNextInfoStructVersion = 1;
inline constexpr std::uint32_t kApiLayerCreateInfoStructVersion = 1;
inline constexpr std::size_t kApiLayerMaxSettingsPathSize = 512;

struct XrApiLayerCreateInfo;
typedef XrResult(XRAPI_PTR* PFN_xrCreateApiLayerInstance)(const XrInstanceCreateInfo* info,
                                                          const XrApiLayerCreateInfo* layer_info,
                                                          XrInstance* instance);

// What the loader offers: the interface and API versions it speaks.
struct XrNegotiateLoaderInfo {
    XrLoaderInterfaceStructs structType;
    std::uint32_t structVersion;
    std::size_t structSize;
    std::uint32_t minInterfaceVersion;
    std::uint32_t maxInterfaceVersion;
    XrVersion minApiVersion;
    XrVersion maxApiVersion;
};

// What a layer answers: the versions it chose and its two entry points.
struct XrNegotiateApiLayerRequest {
    XrLoaderInterfaceStructs structType;
    std::uint32_t structVersion;
    std::size_t structSize;
    std::uint32_t layerInterfaceVersion;
    XrVersion layerApiVersion;
    PFN_xrGetInstanceProcAddr getInstanceProcAddr;
    PFN_xrCreateApiLayerInstance createApiLayerInstance;
};

// What a runtime answers.
struct XrNegotiateRuntimeRequest {
    XrLoaderInterfaceStructs structType;
    std::uint32_t structVersion;
    std::size_t structSize;
    std::uint32_t runtimeInterfaceVersion;
    XrVersion runtimeApiVersion;
    PFN_xrGetInstanceProcAddr getInstanceProcAddr;
};

// One element of the chain below a layer: the next layer, or the runtime at the end.
struct XrApiLayerNextInfo {
    XrLoaderInterfaceStructs structType;
    std::uint32_t structVersion;
    std::size_t structSize;
    char layerName[XR_MAX_API_LAYER_NAME_SIZE];
    PFN_xrGetInstanceProcAddr nextGetInstanceProcAddr;
    PFN_xrCreateApiLayerInstance nextCreateApiLayerInstance;
    XrApiLayerNextInfo* next;
};

// xrCreateApiLayerInstance's extra argument: each layer passes it on with nextInfo advanced.
struct XrApiLayerCreateInfo {
    XrLoaderInterfaceStructs structType;
    std::uint32_t structVersion;
    std::size_t structSize;
    void* loaderInstance;
    char settings_file_location[kApiLayerMaxSettingsPathSize];
    XrApiLayerNextInfo* nextInfo;
};

typedef XrResult(XRAPI_PTR* PFN_xrNegotiateLoaderApiLayerInterface)(
    const XrNegotiateLoaderInfo* loader_info, const char* layer_name,
    XrNegotiateApiLayerRequest* request);
typedef XrResult(XRAPI_PTR* PFN_xrNegotiateLoaderRuntimeInterface)(
    const XrNegotiateLoaderInfo* loader_info, XrNegotiateRuntimeRequest* request);

} // extern "C"
