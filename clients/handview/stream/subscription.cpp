// handview's subscription: display rate, LATEST, what it draws.
#include "clients/handview/stream/subscription.hpp"

namespace handd::view {

v1::Subscription displaySubscription(const DisplayWants& wants) {
    std::vector<v1::Content> contents = {v1::CONTENT_CORRECTED_HAND};
    if (wants.style == HandStyle::OpenXrJoints)
        contents.push_back(v1::CONTENT_OPENXR_JOINTS);
    if (wants.ghost)
        contents.push_back(v1::CONTENT_MEASURED_HAND);
    contents.push_back(v1::CONTENT_SENSORS);
    contents.push_back(v1::CONTENT_OBJECTS);
    return client::displayRateSubscription(wants.display_hz, wants.tick_rate_hz, contents);
}

} // namespace handd::view
