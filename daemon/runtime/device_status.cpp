// A device as status and Welcome show it: the loop's figures beside its driver's own health.
#include "daemon/runtime/device_status.hpp"

#include "daemon/runtime/tick_events.hpp"

namespace handd::runtime {

void fillDeviceStatus(const DeviceView& v, v1::DeviceStatus& out) {
    const drivers::DeviceHealth& h = v.health ? *v.health : drivers::linklessHealth();
    const drivers::DeviceState state = h.state();
    const drivers::DeviceCounters counters = h.counters();
    out.set_role(v.role);
    out.set_spec(v.spec);
    out.set_connected(v.link ? state == drivers::DeviceState::Streaming
                             : v.samples > 0 && v.age_ns >= 0 && v.age_ns < kDeviceLostNs);
    out.set_samples(v.samples);
    out.set_sample_rate_hz(v.rate_hz);
    out.set_last_sample_age_ns(v.age_ns);
    out.set_errors(counters.errors);
    out.set_state(toProto(state));
    out.set_resyncs(counters.resyncs);
    out.set_reconnects(counters.reconnects);
    out.set_last_error(h.lastError());
    out.set_state_since_ns(h.stateSinceNs());
    out.set_stale_after_ns(v.stale_after_ns);
    if (v.role == v1::DEVICE_ROLE_GLOVE)
        out.set_handedness(toProto(v.handedness));
}

} // namespace handd::runtime
