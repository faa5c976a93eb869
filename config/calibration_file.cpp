// The per-user glove calibration file (TOML): layout, gain and offset per channel, DIP coupling.
#include "config/calibration_file.hpp"

#include <array>
#include <cmath>

#include "config/config_error.hpp"
#include "config/toml_read.hpp"
#include "daemon/protocol/bounds.hpp"

namespace handd::config {
namespace {

using tomlread::Where;

constexpr std::array<model::GloveLayout, 4> kLayouts = {
    model::GloveLayout::CyberGlove18, model::GloveLayout::CyberGlove22, model::GloveLayout::FiveDT5,
    model::GloveLayout::FiveDT14};

// One number per channel of the layout, each finite.
void perChannel(const toml::node& node, const Where& at, int channels,
                std::array<double, model::kMaxChannels>& out) {
    const toml::array* array = node.as_array();
    if (!array || static_cast<int>(array->size()) != channels) {
        tomlread::fail(at, "an array of " + std::to_string(channels) +
                               " numbers (one per channel of the layout)");
    }
    for (int c = 0; c < channels; ++c) {
        const Where here{at.file, at.key + "[" + std::to_string(c) + "]"};
        const double v = tomlread::number((*array)[static_cast<std::size_t>(c)], here);
        if (!std::isfinite(v)) {
            tomlread::fail(here, "a finite number");
        }
        out[static_cast<std::size_t>(c)] = v;
    }
}

} // namespace

model::Calibration parseCalibration(std::string_view text, std::string_view source_name) {
    const toml::table root = tomlread::parse(text, source_name);
    const toml::node* layout_node = root.get("layout");
    if (!layout_node) {
        tomlread::fail(Where{source_name, "layout"}, "a glove layout (missing key)");
    }
    const std::string name = tomlread::string(*layout_node, Where{source_name, "layout"});
    const model::GloveLayout* layout = nullptr;
    for (const model::GloveLayout& l : kLayouts) {
        if (model::layoutName(l) == name) {
            layout = &l;
        }
    }
    if (!layout) {
        tomlread::fail(Where{source_name, "layout"},
                       "cyberglove18, cyberglove22, 5dt5 or 5dt14 (got \"" + name + "\")");
    }
    model::Calibration calibration = model::Calibration::defaults(*layout);
    const int channels = model::channelCount(*layout);
    for (const auto& [key, node] : root) {
        const Where here{source_name, std::string(key.str())};
        if (key == "layout") {
            continue;
        } else if (key == "gain") {
            perChannel(node, here, channels, calibration.gain);
        } else if (key == "offset") {
            perChannel(node, here, channels, calibration.offset);
        } else if (key == "dip_from_pip") {
            calibration.dip_from_pip = tomlread::nonNegative(node, here);
        } else {
            tomlread::fail(here, "no such key (known: layout, gain, offset, dip_from_pip)");
        }
    }
    if (const std::string problem = protocol::bounds::calibrationProblem(calibration);
        !problem.empty())
        throw ConfigError(std::string(source_name) + ": " + problem);
    return calibration;
}

model::Calibration loadCalibration(const std::string& path) {
    return parseCalibration(tomlread::readFile(path), path);
}

} // namespace handd::config
