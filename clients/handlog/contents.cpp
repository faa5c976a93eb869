// handlog --contents: the short names of the protocol's Content values.
#include <algorithm>
#include <stdexcept>

#include "clients/handlog/commands.hpp"

namespace handd::handlog {

std::vector<v1::Content> parseContents(std::string_view list) {
    static constexpr std::pair<std::string_view, v1::Content> kNames[] = {
        {"measured", v1::CONTENT_MEASURED_HAND},
        {"corrected", v1::CONTENT_CORRECTED_HAND},
        {"sensors", v1::CONTENT_SENSORS},
        {"objects", v1::CONTENT_OBJECTS},
        {"openxr", v1::CONTENT_OPENXR_JOINTS}};
    std::vector<v1::Content> out;
    while (!list.empty()) {
        const auto comma = list.find(',');
        const auto item = list.substr(0, comma);
        list = comma == std::string_view::npos ? std::string_view{} : list.substr(comma + 1);
        if (item.empty())
            continue;
        bool known = false;
        for (const auto& [name, content] : kNames)
            if (item == name) {
                known = true;
                if (std::find(out.begin(), out.end(), content) == out.end())
                    out.push_back(content);
            }
        if (!known)
            throw std::invalid_argument("unknown content '" + std::string(item) +
                                        "' (known: measured, corrected, sensors, objects, "
                                        "openxr)");
    }
    return out;
}

} // namespace handd::handlog
