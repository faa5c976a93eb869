// handview's colours: the paper's sensor states (§7) and everything around them.
#pragma once

#include "handd/v1/handd.pb.h"

namespace handd::view {

struct Rgb {
    float r = 0, g = 0, b = 0;
};

// Each chosen so that a shaded surface (60-100 % of its colour) is still told apart from
// every other entry and from the background: the snapshot tests classify pixels by it.
inline constexpr Rgb kBackground{0.93f, 0.94f, 0.96f};
inline constexpr Rgb kBone{0.58f, 0.60f, 0.66f};
inline constexpr Rgb kGhost{0.45f, 0.47f, 0.55f};
inline constexpr Rgb kFree{0.98f, 0.80f, 0.66f};       // pale skin
inline constexpr Rgb kCorrection{0.16f, 0.36f, 0.96f}; // blue
inline constexpr Rgb kContact{0.14f, 0.78f, 0.24f};    // green
inline constexpr Rgb kObject{0.82f, 0.30f, 0.24f};
inline constexpr Rgb kNormal{0.0f, 0.0f, 0.0f};
inline constexpr Rgb kPanel{0.10f, 0.11f, 0.14f};
inline constexpr Rgb kText{0.95f, 0.95f, 0.95f};
inline constexpr Rgb kTextWarn{1.0f, 0.72f, 0.30f};
inline constexpr Rgb kTextDim{0.70f, 0.72f, 0.76f};

// Unknown states (a newer daemon) draw as FREE: the sensor is still shown where it is.
inline Rgb stateColour(v1::SensorState state) {
    switch (state) {
    case v1::SENSOR_STATE_CORRECTION:
        return kCorrection;
    case v1::SENSOR_STATE_CONTACT:
        return kContact;
    default:
        return kFree;
    }
}

} // namespace handd::view
