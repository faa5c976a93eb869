// The layer library's one exported symbol: the loader's negotiation, which hands it the entry
// points.
#include <cstring>

#include "clients/openxr/layer_state.hpp"

extern "C" __attribute__((visibility("default"))) XrResult XRAPI_CALL
xrNegotiateLoaderApiLayerInterface(const XrNegotiateLoaderInfo* loader_info, const char* layer_name,
                                   XrNegotiateApiLayerRequest* request) {
    using namespace handd::openxr;
    if (loader_info == nullptr || request == nullptr || layer_name == nullptr ||
        loader_info->structType != XR_LOADER_INTERFACE_STRUCT_LOADER_INFO ||
        loader_info->structVersion != kLoaderInfoStructVersion ||
        loader_info->structSize != sizeof(XrNegotiateLoaderInfo) ||
        request->structType != XR_LOADER_INTERFACE_STRUCT_API_LAYER_REQUEST ||
        request->structVersion != kApiLayerInfoStructVersion ||
        request->structSize != sizeof(XrNegotiateApiLayerRequest))
        return XR_ERROR_INITIALIZATION_FAILED;
    if (std::strcmp(layer_name, kLayerName) != 0)
        return XR_ERROR_INITIALIZATION_FAILED;
    if (loader_info->minInterfaceVersion > kLoaderInterfaceVersion ||
        loader_info->maxInterfaceVersion < kLoaderInterfaceVersion)
        return XR_ERROR_INITIALIZATION_FAILED;
    // OpenXR 1.0: the headers the layer was built with.
    if (XR_VERSION_MAJOR(loader_info->maxApiVersion) < 1 ||
        XR_VERSION_MAJOR(loader_info->minApiVersion) > 1)
        return XR_ERROR_INITIALIZATION_FAILED;
    request->layerInterfaceVersion = kLoaderInterfaceVersion;
    request->layerApiVersion = XR_CURRENT_API_VERSION;
    request->getInstanceProcAddr = &layerGetInstanceProcAddr;
    request->createApiLayerInstance = &layerCreateApiLayerInstance;
    return XR_SUCCESS;
}
