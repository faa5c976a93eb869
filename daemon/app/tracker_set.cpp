// The trackers of several hands: the kinds whose devices share, their claims, the rest alone.
#include "daemon/app/tracker_set.hpp"

#include <algorithm>
#include <span>

#include "config/config_error.hpp"
#include "daemon/app/driver_table.hpp"
#include "drivers/common/tracker_sharing.hpp"
#include "drivers/fastrak/fastrak.hpp"
#include "drivers/flock/flock.hpp"
#include "drivers/polhemus_usb/polhemus_usb.hpp"
#include "drivers/trakstar/trakstar.hpp"

namespace handd::app {
namespace {

namespace d = drivers;
using Claim = d::SensorClaim (*)(std::string_view);
using OpenSensors = std::unique_ptr<d::TrackerDriver> (*)(std::string_view, std::span<const int>);

// The kinds whose one device carries several sensors, each picked by a key of the spec.
struct Shareable {
    const char* kind;
    Claim claim;
    OpenSensors open;
};

constexpr Shareable kShareable[] = {
    {"flock", &d::flock::claimSensor, &d::flock::makeTracker},
    {"fastrak", &d::fastrak::claimSensor, &d::fastrak::makeTracker},
    {"liberty-usb", &d::polhemus_usb::claimLibertySensor, &d::polhemus_usb::makeLibertyTracker},
    {"patriot-usb", &d::polhemus_usb::claimPatriotSensor, &d::polhemus_usb::makePatriotTracker},
    {"trakstar-usb", &d::trakstar::claimSensor, &d::trakstar::makeTracker},
};

std::string kindOf(const std::string& spec) {
    return spec.substr(0, std::min(spec.find(':'), spec.find('?')));
}

const Shareable* shareable(const std::string& spec) {
    const std::string kind = kindOf(spec);
    for (const Shareable& s : kShareable)
        if (kind == s.kind)
            return &s;
    return nullptr;
}

} // namespace

bool multiSensorKind(const std::string& spec) {
    return shareable(spec) != nullptr;
}

std::vector<std::unique_ptr<drivers::TrackerDriver>>
openTrackers(const std::vector<TrackerSpec>& specs) {
    std::vector<std::unique_ptr<drivers::TrackerDriver>> out(specs.size());
    std::vector<d::SensorRequest> requests;
    std::vector<std::size_t> spec_of; // the spec index of each request
    for (std::size_t i = 0; i < specs.size(); ++i) {
        const Shareable* s = shareable(specs[i].spec);
        if (!s)
            continue;
        try {
            requests.push_back(
                {s->claim(specs[i].spec),
                 [open = s->open](const std::string& spec, std::span<const int> sensors) {
                     return open(spec, sensors);
                 }});
        } catch (const d::SpecError& e) {
            throw config::ConfigError(specs[i].origin + ": " + e.what());
        }
        spec_of.push_back(i);
    }
    std::vector<std::unique_ptr<d::TrackerDriver>> shared;
    try {
        shared = d::openSharedTrackers(std::move(requests));
    } catch (const d::SharingError& e) {
        throw config::ConfigError(specs[spec_of[e.second()]].origin + " and " +
                                  specs[spec_of[e.first()]].origin + ": " + e.what());
    } catch (const d::SpecError& e) { // a driver refusing its sensors, naming its spec
        const auto at = std::find_if(specs.begin(), specs.end(),
                                     [&](const TrackerSpec& t) { return t.spec == e.spec(); });
        throw config::ConfigError((at == specs.end() ? specs.front() : *at).origin + ": " +
                                  e.what());
    }
    for (std::size_t r = 0; r < shared.size(); ++r)
        out[spec_of[r]] = std::move(shared[r]);
    for (std::size_t i = 0; i < specs.size(); ++i)
        if (!out[i])
            out[i] = openTracker(specs[i].spec, specs[i].origin);
    return out;
}

} // namespace handd::app
