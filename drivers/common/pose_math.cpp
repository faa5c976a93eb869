// Z-Y-X Euler conversions and quaternion normalisation.
#include "drivers/common/pose_math.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace handd::drivers {

Quat quatFromZyxDegrees(double azimuth, double elevation, double roll) {
    const double k = std::numbers::pi / 360.0; // half angle in radians
    const double cz = std::cos(azimuth * k), sz = std::sin(azimuth * k);
    const double cy = std::cos(elevation * k), sy = std::sin(elevation * k);
    const double cx = std::cos(roll * k), sx = std::sin(roll * k);
    return {cz * cy * cx + sz * sy * sx, cz * cy * sx - sz * sy * cx, cz * sy * cx + sz * cy * sx,
            sz * cy * cx - cz * sy * sx};
}

std::array<double, 3> zyxDegreesFromQuat(const Quat& q) {
    const auto [w, x, y, z] = q;
    const double deg = 180.0 / std::numbers::pi;
    const double sin_el = std::clamp(2.0 * (w * y - z * x), -1.0, 1.0);
    const double az = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
    const double roll = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
    return {az * deg, std::asin(sin_el) * deg, roll * deg};
}

bool normaliseQuat(Quat& q, double min_norm, double max_norm) {
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!std::isfinite(n) || n < min_norm || n > max_norm)
        return false;
    const double s = (q[0] < 0.0 ? -1.0 : 1.0) / n;
    for (double& c : q)
        c *= s;
    return true;
}

} // namespace handd::drivers
