// The config file's [[hand]] tables: each hand's side, devices, files and tracker mounting.
#include "daemon/app/hand_options.hpp"

#include <filesystem>

#include "config/config_error.hpp"
#include "config/toml_read.hpp"
#include "daemon/app/options.hpp"
#include "daemon/app/tracker_options.hpp"
#include "drivers/common/tracker_sharing.hpp"

namespace handd::app {
namespace {

namespace tomlread = config::tomlread;
using tomlread::Where;

constexpr const char* kHandKeys =
    "side, glove, tracker, hand, calibration, tracker_from_wrist, world_from_transmitter, "
    "hemisphere, units";

std::string relativeTo(std::string_view file, const std::string& path) {
    std::filesystem::path p = path;
    if (p.is_relative())
        p = std::filesystem::path(file).parent_path() / p;
    return p.string();
}

HandOptions readHand(const toml::table& table, std::string_view file, std::size_t index) {
    HandOptions h;
    const std::string name = "hand[" + std::to_string(index) + "]";
    h.origin = std::string(file) + ": " + name;
    bool glove = false, tracker = false;
    for (const auto& [key, node] : table) {
        const std::string k(key.str());
        const Where at{file, name + "." + k};
        const std::string origin = std::string(file) + ": " + at.key;
        if (k == "side") {
            const std::string word = tomlread::string(node, at);
            if (word != "left" && word != "right")
                tomlread::fail(at, "left or right (got \"" + word + "\")");
            h.side = word == "left" ? model::Side::Left : model::Side::Right;
            h.side_origin = origin;
        } else if (k == "glove") {
            h.glove = tomlread::string(node, at);
            h.glove_origin = origin;
            glove = true;
        } else if (k == "tracker") {
            h.tracker = tomlread::string(node, at);
            h.tracker_origin = origin;
            tracker = true;
        } else if (k == "hand") {
            h.hand_file = relativeTo(file, tomlread::fileName(node, at));
        } else if (k == "calibration") {
            h.calibration_file = relativeTo(file, tomlread::fileName(node, at));
        } else if (k == "tracker_from_wrist") {
            h.tracker_from_wrist = readPose(node, at);
        } else if (k == "world_from_transmitter") {
            h.world_from_transmitter = readPose(node, at);
        } else if (k == "hemisphere") {
            const std::string word = tomlread::string(node, at);
            h.hemisphere = hemisphereAxis(word);
            if (!h.hemisphere)
                tomlread::fail(at,
                               "forward, aft, right, left, lower or upper (got \"" + word + "\")");
        } else if (k == "units") {
            const std::string word = tomlread::string(node, at);
            h.metres_per_unit = metresPerUnit(word);
            if (!h.metres_per_unit)
                tomlread::fail(at, "m, cm, mm or in (got \"" + word + "\")");
        } else {
            tomlread::fail(at, std::string("no such key (known: ") + kHandKeys + ")");
        }
    }
    // Each hand names its own devices: a default "sim" beside a real glove would be a hand
    // that plays a scenario no one asked for.
    if (!glove)
        tomlread::fail({file, name + ".glove"}, "a glove spec (each [[hand]] names its glove)");
    if (!tracker)
        tomlread::fail({file, name + ".tracker"},
                       "a tracker spec (each [[hand]] names its tracker)");
    for (const auto& [spec, origin] :
         {std::pair{h.glove, h.glove_origin}, std::pair{h.tracker, h.tracker_origin}})
        if (spec.rfind("replay", 0) == 0)
            throw config::ConfigError(origin + ": expected a device, not a replay (a replay takes "
                                               "both hands from its recording: --glove "
                                               "replay:FILE --tracker replay:FILE, without "
                                               "[[hand]] tables)");
    return h;
}

std::string queryValue(const std::string& spec, const std::string& key) {
    const auto q = spec.find('?');
    if (q == std::string::npos)
        return {};
    std::string_view rest = std::string_view(spec).substr(q + 1);
    while (!rest.empty()) {
        const auto amp = rest.find('&');
        const std::string_view pair = rest.substr(0, amp);
        if (pair.substr(0, key.size() + 1) == key + "=")
            return std::string(pair.substr(key.size() + 1));
        rest = amp == std::string_view::npos ? std::string_view() : rest.substr(amp + 1);
    }
    return {};
}

} // namespace

std::vector<HandOptions> readHandTables(const toml::node& node, std::string_view file) {
    const toml::array* array = node.as_array();
    if (!array || !array->is_array_of_tables())
        tomlread::fail({file, "hand"}, "[[hand]] tables");
    if (array->size() > kMaxHandTables)
        tomlread::fail({file, "hand"}, "at most " + std::to_string(kMaxHandTables) +
                                           " [[hand]] tables (got " +
                                           std::to_string(array->size()) + ")");
    std::vector<HandOptions> hands;
    for (std::size_t i = 0; i < array->size(); ++i)
        hands.push_back(readHand(*(*array)[i].as_table(), file, i));
    // Two hands are told apart by their tables' sides, never by what a glove reports.
    if (hands.size() > 1)
        for (std::size_t i = 0; i < hands.size(); ++i)
            if (!hands[i].side)
                tomlread::fail({file, "hand[" + std::to_string(i) + "].side"},
                               "left or right (with two hands each [[hand]] says its side)");
    return hands;
}

std::vector<HandOptions> handsOf(const Options& o) {
    if (!o.hands.empty())
        return o.hands;
    HandOptions h;
    h.glove = o.glove;
    h.glove_origin = o.glove_origin;
    h.tracker = o.tracker;
    h.tracker_origin = o.tracker_origin;
    h.hand_file = o.hand_file;
    h.calibration_file = o.calibration_file;
    return {h};
}

std::string gloveDevice(const std::string& spec) {
    const std::string base = spec.substr(0, spec.find('?'));
    const auto colon = base.find(':');
    const std::string kind = base.substr(0, colon);
    if (kind == "sim" || kind.empty())
        return {};
    if (colon != std::string::npos && colon + 1 < base.size())
        return drivers::devicePath(base.substr(colon + 1));
    return kind + "?serial=" + queryValue(spec, "serial");
}

void checkHands(const std::vector<HandOptions>& hands) {
    for (std::size_t i = 0; i < hands.size(); ++i)
        for (std::size_t j = i + 1; j < hands.size(); ++j) {
            const std::string a = gloveDevice(hands[i].glove);
            if (!a.empty() && a == gloveDevice(hands[j].glove))
                throw config::ConfigError(hands[j].glove_origin + " and " + hands[i].glove_origin +
                                          ": \"" + hands[j].glove + "\" and \"" + hands[i].glove +
                                          "\" name one glove (" + a +
                                          "): each hand needs a glove of its own");
        }
}

} // namespace handd::app
