// handd_floor's command line.
#include "tests/bench/floor/args.hpp"

#include <cmath>
#include <stdexcept>

namespace handd::floor {

const char* const kUsage =
    "usage: handd_floor --listen tcp://127.0.0.1:PORT [--listen unix:PATH] [--rate HZ]\n"
    "                   [--duration S] [--fifo PRIORITY] [--frame-bytes N]\n"
    "The host's floor for handd_load (--daemon PATH/handd_floor): one thread that, every\n"
    "tick, writes one frame of N bytes (default 6332, handd's with all contents) to every\n"
    "client with one send(), at the Hello's max_rate_hz if it asks for one. No model, no\n"
    "hand-off, no age bound, no protocol beyond Hello and Frame. --fifo: SCHED_FIFO priority\n"
    "of that thread (default 20, handd's loop thread; 0: normal). Prints handd's status line\n"
    "on stderr once a second. handd's --glove/--tracker/--config VALUE and --status are\n"
    "accepted and ignored, so handd_load can start it as it starts handd.\n";

namespace {

double number(const std::string& flag, const std::string& value, double lo, double hi) {
    std::size_t used = 0;
    double v = 0;
    try {
        v = std::stod(value, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != value.size() || !std::isfinite(v) || v < lo || v > hi)
        throw std::invalid_argument(flag + " wants a number in [" + std::to_string(lo) + ", " +
                                    std::to_string(hi) + "], not '" + value + "'");
    return v;
}

} // namespace

Args parseArgs(int argc, char** argv) {
    Args a;
    bool tcp = false;
    for (int i = 1; i < argc; ++i) {
        const std::string k = argv[i];
        if (k == "--status")
            continue;
        if (i + 1 >= argc)
            throw std::invalid_argument(k + " needs a value (or is unknown)");
        const std::string v = argv[++i];
        if (k == "--listen") {
            const std::string tcp_prefix = "tcp://127.0.0.1:";
            if (v.rfind(tcp_prefix, 0) == 0) {
                a.tcp_port =
                    static_cast<std::uint16_t>(number(k, v.substr(tcp_prefix.size()), 1, 65535));
                tcp = true;
            } else if (v.rfind("unix:", 0) == 0 && v.size() > 5) {
                a.unix_path = v.substr(5);
            } else {
                throw std::invalid_argument(
                    "--listen takes tcp://127.0.0.1:PORT or unix:PATH, not " + v);
            }
        } else if (k == "--rate") {
            a.rate_hz = number(k, v, 1, 10000);
        } else if (k == "--duration") {
            a.duration_s = number(k, v, 0.1, 86400);
        } else if (k == "--fifo") {
            a.fifo_priority = static_cast<int>(number(k, v, 0, 99));
        } else if (k == "--frame-bytes") {
            a.frame_bytes = static_cast<std::size_t>(number(k, v, 64, 1 << 20));
        } else if (k != "--glove" && k != "--tracker" && k != "--config") {
            throw std::invalid_argument("unknown option " + k);
        }
    }
    if (!tcp)
        throw std::invalid_argument("--listen tcp://127.0.0.1:PORT is required");
    return a;
}

} // namespace handd::floor
