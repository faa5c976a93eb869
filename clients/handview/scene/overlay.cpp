// The overlay's words and boxes.
#include "clients/handview/scene/overlay.hpp"

#include <algorithm>
#include <cstdio>

#include "clients/handview/scene/font.hpp"

namespace handd::view {

namespace {

std::string format(const char* fmt, double a) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), fmt, a);
    return buf;
}

std::string ms(const std::optional<double>& v) {
    return v ? format("%.2f ms", *v) : std::string("-");
}

Panel makePanel(std::vector<TextLine> lines, int scale) {
    Panel p;
    p.scale = scale;
    int widest = 0;
    for (const auto& l : lines)
        widest = std::max(widest, textWidth(l.text, scale));
    p.width = widest + 2 * panelPadding(scale);
    p.height = static_cast<int>(lines.size()) * kLineAdvance * scale + 2 * panelPadding(scale);
    p.lines = std::move(lines);
    return p;
}

} // namespace

std::vector<TextLine> statusLines(const StatusInfo& s) {
    std::vector<TextLine> out;
    out.push_back({s.source, kTextDim});
    out.push_back({s.connection, s.connection_ok ? kText : kTextWarn});
    auto rate = [](const char* what, double hz, const char* fmt) {
        return std::string(what) + (hz > 0.0 ? format(fmt, hz) : std::string("-"));
    };
    out.push_back(
        {rate("tick ", s.tick_hz, "%.0f Hz") + format(" (nominal %.0f)", s.nominal_tick_hz),
         kText});
    out.push_back(
        {rate("frames ", s.frame_hz, "%.1f/s") +
             (s.decimation > 1 ? " (every " + std::to_string(s.decimation) + "th tick)" : ""),
         kText});
    if (s.clock_rtt_ms) {
        out.push_back({"latency: tick->recv " + ms(s.latency_receive_ms), kText});
        out.push_back({"         tick->draw " + ms(s.latency_draw_ms), kText});
    } else if (s.live) {
        out.push_back({"latency: no Pong yet", kTextWarn});
    }
    out.push_back({"drops " + std::to_string(s.frames_dropped) + "  conflated " +
                       std::to_string(s.frames_conflated) + "  seq " + std::to_string(s.seq),
                   s.frames_dropped > 0 ? kTextWarn : kText});
    for (const auto& d : s.devices)
        out.push_back(
            {d.role + ": " + (d.ok ? "ok" : "LOST") + (d.detail.empty() ? "" : "  ") + d.detail,
             d.ok ? kText : kTextWarn});
    for (const auto& o : s.objects)
        out.push_back({"object " + std::to_string(o.id) + " " + o.shape + ": " + o.grasp, kText});
    return out;
}

std::vector<TextLine> helpLines() {
    return {
        {"drag left: orbit   drag right/middle: pan   wheel: zoom"},
        {"arrows: orbit   +/-: zoom   R: reset camera   F: follow the hand"},
        {"G: measured hand (ghost)   J: bones / OpenXR joints   N: normals"},
        {"X: sensors over everything   P: pause (replay)   S: screenshot (PNG)"},
        {"H: hide help   Q/Esc: quit"},
    };
}

int overlayScale(Viewport viewport) {
    return viewport.height >= 720 ? 2 : 1;
}

std::vector<Panel> layoutOverlay(const StatusInfo& info, HelpPanel help, Viewport viewport) {
    const int scale = overlayScale(viewport);
    std::vector<Panel> panels;
    Panel status = makePanel(statusLines(info), scale);
    status.x = 0;
    status.y = 0;
    panels.push_back(std::move(status));
    if (help != HelpPanel::None) {
        Panel keys = help == HelpPanel::Full ? makePanel(helpLines(), scale)
                                             : makePanel({{"H: keys", kTextDim}}, scale);
        keys.x = 0;
        keys.y = std::max(0, viewport.height - keys.height);
        panels.push_back(std::move(keys));
    }
    for (auto& p : panels) {
        p.width = std::min(p.width, viewport.width);
        p.height = std::min(p.height, viewport.height);
    }
    return panels;
}

} // namespace handd::view
