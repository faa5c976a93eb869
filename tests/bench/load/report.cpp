// One run's figures, printed as a table and written as JSON.
#include "tests/bench/load/report.hpp"

#include <cstdio>

namespace handd::load {
namespace {

std::string jsonString(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\')
            out += '\\';
        if (static_cast<unsigned char>(c) >= 0x20)
            out += c;
    }
    return out + "\"";
}

} // namespace

void printTable(const std::vector<RunResult>& runs) {
    std::printf("%-5s %-5s %-6s %4s | %8s %8s %8s %8s | %7s %7s | %7s %7s | %6s %6s | %6s %7s "
                "%7s | %6s | %6s %6s %6s %6s | %s\n",
                "trans", "mode", "place", "N", "p50us", "p99us", "p99.9us", "maxus", "1st50",
                "last50", "fps/cl", "fpsmin", "gaps", "drops", "cpu%", "rssMiB", "hwmMiB", "ldcpu%",
                "jit99", "jitmax", "missed", "B/frm", "notes");
    for (const auto& r : runs) {
        const auto& c = r.clients;
        std::string notes = r.error;
        if (c.failed)
            notes += std::to_string(c.failed) + " clients failed: " + c.first_error;
        if (!r.daemon_alive)
            notes += " daemon died";
        char jit99[16] = "n/a", jitmax[16] = "n/a", missed[16] = "n/a";
        if (r.loop.lines) {
            std::snprintf(jit99, sizeof(jit99), "%.0f", r.loop.jitter_p99_us);
            std::snprintf(jitmax, sizeof(jitmax), "%.0f", r.loop.jitter_max_us);
            std::snprintf(missed, sizeof(missed), "%llu",
                          static_cast<unsigned long long>(r.loop.missed));
        }
        std::printf("%-5s %-5s %-6s %4d | %8.1f %8.1f %8.1f %8.1f | %7.1f %7.1f | %7.1f %7.1f | "
                    "%6llu %6llu | %6.1f %7.1f %7.1f | %6.1f | %6s %6s %6s %6.0f | %s\n",
                    r.transport.c_str(), r.mode.c_str(), r.placement.c_str(), c.clients, c.p50_us,
                    c.p99_us, c.p999_us, c.max_us, c.first_p50_us, c.last_p50_us, c.fps_mean,
                    c.fps_min, static_cast<unsigned long long>(c.gaps),
                    static_cast<unsigned long long>(c.dropped), r.cpu_percent,
                    static_cast<double>(r.rss_kib) / 1024.0,
                    static_cast<double>(r.hwm_kib) / 1024.0, r.load_cpu_percent, jit99, jitmax,
                    missed, c.bytes_per_frame, notes.c_str());
    }
    std::printf("1st50/last50: the median latency of the client served first / last.\n"
                "cpu%%: the daemon's; ldcpu%%: the clients' (the load process, or the sum of "
                "its children).\njit99/jitmax/missed: the daemon's --status line (worst "
                "per-second loop wake-up p99/max, missed ticks) over the window; n/a if none was "
                "printed.\n");
}

void printGoals(const std::vector<RunResult>& runs) {
    for (const auto& r : runs) {
        if (r.transport != "tcp" || r.mode != "epoll" || r.clients.clients != 64)
            continue;
        auto line = [](const char* what, bool ok, const std::string& got) {
            std::printf("  %-34s %-4s %s\n", what, ok ? "PASS" : "FAIL", got.c_str());
        };
        std::printf("Goals at 64 clients, TCP, one load process, placement %s:\n",
                    r.placement.c_str());
        const auto& c = r.clients;
        line("p99 latency <= 500 us", c.p99_us <= 500, std::to_string(c.p99_us) + " us");
        if (r.loop.lines) {
            line("loop jitter p99 <= 200 us", r.loop.jitter_p99_us <= 200,
                 std::to_string(r.loop.jitter_p99_us) + " us");
            line("no missed tick", r.loop.missed == 0, std::to_string(r.loop.missed));
        } else
            std::printf("  loop jitter / missed ticks: not reported by the daemon\n");
        line("no lost frame", c.gaps == 0 && c.dropped == 0,
             std::to_string(c.gaps) + " gaps, " + std::to_string(c.dropped) + " dropped");
        line("daemon CPU <= 50% of one core", r.cpu_percent <= 50,
             std::to_string(r.cpu_percent) + " %");
        line("RSS (VmHWM) <= 32 MiB", r.hwm_kib <= 32 * 1024,
             std::to_string(r.hwm_kib / 1024.0) + " MiB");
    }
}

bool writeJson(const std::string& path, const RunSettings& st, const std::vector<RunResult>& runs) {
    FILE* f = std::fopen(path.c_str(), "w");
    if (!f)
        return false;
    std::fprintf(f,
                 "{\n  \"rate_hz\": %g, \"warmup_s\": %g, \"duration_s\": %g, \"contents\": %s, "
                 "\"cores\": %d,\n  \"runs\": [\n",
                 st.rate_hz, st.warmup_s, st.duration_s, jsonString(st.contents).c_str(), st.cores);
    for (std::size_t i = 0; i < runs.size(); ++i) {
        const auto& r = runs[i];
        const auto& c = r.clients;
        std::fprintf(
            f,
            "    {\"transport\": %s, \"mode\": %s, \"placement\": %s, \"clients\": %d, "
            "\"failed_clients\": %d, "
            "\"window_s\": %.3f,\n     \"latency_us\": {\"p50\": %.1f, \"p99\": %.1f, "
            "\"p999\": %.1f, \"max\": %.1f, \"first_client_p50\": %.1f, \"last_client_p50\": "
            "%.1f},\n     \"frames_per_client_per_s\": {\"mean\": %.1f, "
            "\"min\": %.1f}, \"bytes_per_frame\": %.0f, \"frames\": %llu, \"seq_gaps\": %llu, "
            "\"frames_dropped\": %llu,\n"
            "     \"daemon\": {\"cpu_percent_of_core\": %.1f, \"vmrss_kib\": %ld, "
            "\"vmhwm_kib\": %ld, \"alive\": %s},\n     \"clients_cpu_percent_of_core\": %.1f, "
            "\"loop\": ",
            jsonString(r.transport).c_str(), jsonString(r.mode).c_str(),
            jsonString(r.placement).c_str(), c.clients, c.failed, r.window_s, c.p50_us, c.p99_us,
            c.p999_us, c.max_us, c.first_p50_us, c.last_p50_us, c.fps_mean, c.fps_min,
            c.bytes_per_frame, static_cast<unsigned long long>(c.frames),
            static_cast<unsigned long long>(c.gaps), static_cast<unsigned long long>(c.dropped),
            r.cpu_percent, r.rss_kib, r.hwm_kib, r.daemon_alive ? "true" : "false",
            r.load_cpu_percent);
        if (r.loop.lines)
            std::fprintf(f,
                         "{\"status_lines\": %d, \"jitter_p99_us\": %.0f, \"jitter_max_us\": "
                         "%.0f, \"missed_ticks\": %llu, \"min_rate_hz\": %.1f}",
                         r.loop.lines, r.loop.jitter_p99_us, r.loop.jitter_max_us,
                         static_cast<unsigned long long>(r.loop.missed), r.loop.measured_rate_hz);
        else
            std::fprintf(f, "null");
        std::fprintf(f, ", \"error\": %s}%s\n",
                     jsonString(r.error + (c.failed ? " " + c.first_error : "")).c_str(),
                     i + 1 < runs.size() ? "," : "");
    }
    std::fprintf(f, "  ]\n}\n");
    return std::fclose(f) == 0;
}

} // namespace handd::load
