// Test helper for the USB / HID drivers on fake transports: captures as replay input, timings.
#pragma once

#include <string>
#include <vector>

#include "tests/emulators/handd_fake/capture_file.hpp"
#include "tests/unit/capture_check.hpp"
#include "tests/unit/driver_harness.hpp"

namespace handd::testing {

inline fake::Capture capture(const std::string& name) {
    return fake::readCapture((kDataDir / name).string());
}

inline std::vector<std::string> expected(const std::string& capture_name) {
    return fake::readExpected(
        (kDataDir / std::filesystem::path(capture_name).replace_extension(".expected")).string());
}

// Splits a report capture into its reports.
inline std::vector<std::vector<std::uint8_t>> reports(const fake::Capture& c, std::size_t size) {
    std::vector<std::vector<std::uint8_t>> out;
    for (std::size_t i = 0; i + size <= c.bytes.size(); i += size)
        out.emplace_back(c.bytes.begin() + static_cast<std::ptrdiff_t>(i),
                         c.bytes.begin() + static_cast<std::ptrdiff_t>(i + size));
    return out;
}

// Unplug: Lost within 100 ms of it (the fake fails the pending read at once, so the bound
// is on the driver alone); replug: streaming again within 1 s, one reconnection counted.
template <class Device>
void checkUnplugReplug(Device& device, const drivers::DeviceHealth& health) {
    ASSERT_TRUE(waitState(health, drivers::DeviceState::Streaming)) << health.lastError();
    const auto reconnects = health.counters().reconnects;
    const std::int64_t unplugged_ns = wire::monotonicNs();
    device.unplug();
    ASSERT_TRUE(waitState(health, drivers::DeviceState::Lost, 2000ms));
    EXPECT_LT(health.stateSinceNs() - unplugged_ns, 100'000'000) << "loss noticed late";
    // Reopen attempts fail while unplugged: counted, still lost.
    ASSERT_TRUE(waitFor([&] { return health.counters().errors >= 2; }, 2000ms));
    EXPECT_EQ(health.state(), drivers::DeviceState::Lost);
    const std::int64_t replugged_ns = wire::monotonicNs();
    device.replug();
    ASSERT_TRUE(waitState(health, drivers::DeviceState::Streaming, 3000ms)) << health.lastError();
    EXPECT_LT(health.stateSinceNs() - replugged_ns, 1'000'000'000) << "resumed late";
    EXPECT_EQ(health.counters().reconnects, reconnects + 1);
}

} // namespace handd::testing
