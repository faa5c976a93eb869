// Fuzz target: the daemon's config file refuses with ConfigError or sets values in bounds.
#include <cmath>
#include <cstdint>

#include "config/config_error.hpp"
#include "daemon/app/options.hpp"
#include "tests/fuzz/fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace handd;
    app::Options o;
    try {
        app::applyConfigText(fuzz::text(data, size), "fuzz.toml", o);
    } catch (const config::ConfigError&) {
        return 0;
    }
    fuzz::require(o.rate_hz >= 1.0 && o.rate_hz <= 10000.0);
    fuzz::require(o.realtime_priority >= 0 && o.realtime_priority <= 99);
    const auto& s = o.server;
    fuzz::require(s.max_clients >= 1 && s.max_clients <= 100'000);
    fuzz::require(s.max_message_bytes >= 1024 && s.queued_bytes_budget >= (1u << 20));
    fuzz::require(s.handshake_timeout.count() >= 50 && s.write_timeout.count() >= 10);
    fuzz::require(std::isfinite(o.params.kt) && std::isfinite(o.params.mu_max));
    return 0;
}
