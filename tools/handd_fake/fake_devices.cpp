// Building the emulated devices from the options.
#include "tools/handd_fake/fake_devices.hpp"

namespace handd::fake {

std::unique_ptr<EmulatedDevice> makeDevice(const std::string& name, const FakeOptions& o) {
    const DeviceOptions base{&o.motion, o.rate_hz, o.left};
    if (name == "cyberglove")
        return makeCyberGlove(base, {o.cyberglove.value_or(22)});
    if (name == "5dt")
        return makeFiveDt(base, {o.fivedt.value_or(5), o.fivedt_ten_bytes});
    if (name == "flock")
        return makeFlock(base, {o.flock.value_or(1), o.flock_ert, o.flock_asleep,
                                o.format == "angles" ? "angles" : "quaternion"});
    if (name == "fastrak")
        return makeFastrak(base, {o.fastrak.value_or(1), o.format != "ascii"});
    return nullptr;
}

std::vector<std::unique_ptr<EmulatedDevice>> makeDevices(const FakeOptions& o) {
    std::vector<std::unique_ptr<EmulatedDevice>> devices;
    if (o.cyberglove)
        devices.push_back(makeDevice("cyberglove", o));
    for (int k = 2; o.cyberglove && k <= o.cybergloves; ++k)
        devices.push_back(makeCyberGlove({&o.motion, o.rate_hz, o.left},
                                         {*o.cyberglove, "cyberglove" + std::to_string(k)}));
    if (o.fivedt)
        devices.push_back(makeDevice("5dt", o));
    if (o.flock)
        devices.push_back(makeDevice("flock", o));
    if (o.fastrak)
        devices.push_back(makeDevice("fastrak", o));
    return devices;
}

} // namespace handd::fake
