// One run's figures, printed as a table and written as JSON.
#include "tests/bench/load/report.hpp"

#include <algorithm>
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

std::string deliveryLabel(const RunResult& r) {
    if (r.delivery == "every")
        return "every";
    char buf[32];
    if (r.max_rate_hz > 0)
        std::snprintf(buf, sizeof(buf), "lat@%g%s", r.max_rate_hz, r.paced ? "p" : "");
    else
        std::snprintf(buf, sizeof(buf), "latest%s", r.paced ? "-p" : "");
    return buf;
}

void printRow(const RunResult& r, const Summary& c, const std::string& deliv, const char* jit99,
              const char* jitmax, const char* missed, const std::string& notes) {
    std::printf("%-5s %-5s %-7s %-8s %4d | %8.1f %8.1f %8.1f %8.1f | %8.1f | %7.1f %7.1f | %7.1f "
                "%7.1f | %6llu %6llu | %6.1f %7.1f %7.1f | %6.1f | %6s %6s %6s %6.0f | %s\n",
                r.transport.c_str(), r.mode.c_str(), r.placement.c_str(), deliv.c_str(), c.clients,
                c.p50_us, c.p99_us, c.p999_us, c.max_us, c.newest_p99_us, c.first_p50_us,
                c.last_p50_us, c.fps_mean, c.fps_min, static_cast<unsigned long long>(c.gaps),
                static_cast<unsigned long long>(c.dropped), r.cpu_percent,
                static_cast<double>(r.rss_kib) / 1024.0, static_cast<double>(r.hwm_kib) / 1024.0,
                r.load_cpu_percent, jit99, jitmax, missed, c.bytes_per_frame, notes.c_str());
}

void printTable(const std::vector<RunResult>& runs) {
    std::printf("%-5s %-5s %-7s %-8s %4s | %8s %8s %8s %8s | %8s | %7s %7s | %7s %7s | %6s %6s | "
                "%6s %7s %7s | %6s | %6s %6s %6s %6s | %s\n",
                "trans", "mode", "place", "deliv", "N", "p50us", "p99us", "p99.9us", "maxus",
                "new99us", "1st50", "last50", "fps/cl", "fpsmin", "gaps", "drops", "cpu%", "rssMiB",
                "hwmMiB", "ldcpu%", "jit99", "jitmax", "missed", "B/frm", "notes");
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
        printRow(r, c, deliveryLabel(r), jit99, jitmax, missed, notes);
        if (r.loggers.clients > 0)
            printRow(r, r.loggers, "+every", jit99, jitmax, missed,
                     r.loggers.failed ? std::to_string(r.loggers.failed) +
                                            " loggers failed: " + r.loggers.first_error
                                      : "loggers beside the row above");
    }
    std::printf("latency: frame age at receipt, CLOCK_MONOTONIC after the read() minus "
                "Frame.tick_monotonic_ns, every frame read.\nnew99us: p99 of the newest frame of "
                "each read() only, the one a conflating client (clients/lib, handview) draws.\n"
                "deliv: every = EVERY_FRAME, latest = LATEST every tick, "
                "lat@R = LATEST at most R Hz, -p / p: paced (FrameRead after each read), "
                "+every = the EVERY_FRAME loggers of the same run.\n"
                "1st50/last50: the median latency of the client served first / last.\n"
                "cpu%%: the daemon's; ldcpu%%: the clients' (the load process, or the sum of "
                "its children).\njit99/jitmax/missed: the daemon's --status line (worst "
                "per-second loop wake-up p99/max, missed ticks) over the window; n/a if none was "
                "printed.\n");
}

void printSpread(const std::vector<RunResult>& reps) {
    if (reps.empty())
        return;
    std::printf("  %s %s %s %s %d: p99 of each run (us):", reps[0].transport.c_str(),
                reps[0].mode.c_str(), reps[0].placement.c_str(), deliveryLabel(reps[0]).c_str(),
                reps[0].clients.clients);
    double worst = 0;
    for (const auto& r : reps) {
        std::printf(" %.0f", r.clients.p99_us);
        worst = std::max(worst, r.clients.p99_us);
    }
    std::printf("; max %.0f\n", worst);
}

void printGoals(const std::vector<RunResult>& runs) {
    // The goal is judged on every frame read; the frame a conflating client draws beside it.
    auto ages = [](const Summary& c) {
        return std::to_string(c.p99_us) + " us every frame read; " +
               std::to_string(c.newest_p99_us) + " us the newest of each read";
    };
    auto line = [](const char* what, bool ok, const std::string& got) {
        std::printf("  %-40s %-4s %s\n", what, ok ? "PASS" : "FAIL", got.c_str());
    };
    for (const auto& r : runs) {
        const auto& c = r.clients;
        if (r.mode == "fork" && r.delivery == "latest" && r.max_rate_hz == 0 && c.clients == 64 &&
            r.loggers.clients == 0) {
            std::printf("Goals of 64 forked LATEST clients wanting every tick, %s:\n",
                        r.placement.c_str());
            line("p99 age <= 2 ms (median run)", c.p99_us <= 2000, ages(c));
        }
        if (r.mode == "fork" && r.delivery == "latest" && r.max_rate_hz > 0 &&
            r.loggers.clients > 0) {
            std::printf("Goals of the lab mix, %s:\n", r.placement.c_str());
            line("renderers p99 age <= 1 ms", c.p99_us <= 1000, ages(c));
            line("loggers 0 gaps, 0 drops", r.loggers.gaps == 0 && r.loggers.dropped == 0,
                 std::to_string(r.loggers.gaps) + " gaps, " + std::to_string(r.loggers.dropped) +
                     " dropped");
            line("daemon CPU <= 20% of a core", r.cpu_percent <= 20,
                 std::to_string(r.cpu_percent) + " %");
        }
    }
    for (const auto& r : runs) {
        if (r.mode != "epoll" || r.delivery != "latest" || r.loggers.clients == 0)
            continue;
        // The large scene's (--preset objects-10k): what moves is all a frame carries.
        const auto& c = r.clients;
        const auto& l = r.loggers;
        std::printf("Goals of %d LATEST viewers + %d EVERY_FRAME loggers, %s:\n", c.clients,
                    l.clients, r.placement.c_str());
        const std::uint32_t most = std::max(c.frame_bytes_max, l.frame_bytes_max);
        line("frame bytes median and max < 4 kB",
             most < 4096 && c.frame_bytes_p50 < 4096 && l.frame_bytes_p50 < 4096,
             "viewers " + std::to_string(c.frame_bytes_p50) + " / " +
                 std::to_string(c.frame_bytes_max) + " B, loggers " +
                 std::to_string(l.frame_bytes_p50) + " / " + std::to_string(l.frame_bytes_max) +
                 " B (median / max)");
        line("loggers 0 gaps, 0 drops", l.gaps == 0 && l.dropped == 0 && l.failed == 0,
             std::to_string(l.gaps) + " gaps, " + std::to_string(l.dropped) + " dropped");
        line("viewers 0 drops, none failed", c.dropped == 0 && c.failed == 0,
             std::to_string(c.dropped) + " dropped, " + std::to_string(c.failed) + " failed");
    }
    for (const auto& r : runs) {
        if (r.delivery != "every")
            continue;
        if (r.transport != "tcp" || r.mode != "epoll" || r.clients.clients != 64)
            continue;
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
                 "\"cores\": %d, \"preset\": %s, \"repeat\": %d,\n  \"loadavg_start\": %s, "
                 "\"loadavg_end\": %s,\n  \"runs\": [\n",
                 st.rate_hz, st.warmup_s, st.duration_s, jsonString(st.contents).c_str(), st.cores,
                 jsonString(st.preset).c_str(), st.repeat, jsonString(st.loadavg_start).c_str(),
                 jsonString(st.loadavg_end).c_str());
    for (std::size_t i = 0; i < runs.size(); ++i) {
        const auto& r = runs[i];
        const auto& c = r.clients;
        std::fprintf(
            f,
            "    {\"transport\": %s, \"mode\": %s, \"placement\": %s, \"delivery\": %s, "
            "\"max_rate_hz\": %g, \"paced\": %s, \"clients\": %d, "
            "\"failed_clients\": %d, "
            "\"window_s\": %.3f,\n     \"latency_us\": {\"p50\": %.1f, \"p99\": %.1f, "
            "\"p999\": %.1f, \"max\": %.1f, \"first_client_p50\": %.1f, \"last_client_p50\": "
            "%.1f},\n     \"newest_per_read_age_us\": {\"p50\": %.1f, \"p99\": %.1f, \"p999\": "
            "%.1f},"
            "\n     \"frames_per_client_per_s\": {\"mean\": %.1f, "
            "\"min\": %.1f}, \"bytes_per_frame\": %.0f, \"frames\": %llu, \"seq_gaps\": %llu, "
            "\"frames_dropped\": %llu,\n"
            "     \"daemon\": {\"cpu_percent_of_core\": %.1f, \"vmrss_kib\": %ld, "
            "\"vmhwm_kib\": %ld, \"alive\": %s},\n     \"clients_cpu_percent_of_core\": %.1f, "
            "\"loop\": ",
            jsonString(r.transport).c_str(), jsonString(r.mode).c_str(),
            jsonString(r.placement).c_str(), jsonString(r.delivery).c_str(), r.max_rate_hz,
            r.paced ? "true" : "false", c.clients, c.failed, r.window_s, c.p50_us, c.p99_us,
            c.p999_us, c.max_us, c.first_p50_us, c.last_p50_us, c.newest_p50_us, c.newest_p99_us,
            c.newest_p999_us, c.fps_mean, c.fps_min, c.bytes_per_frame,
            static_cast<unsigned long long>(c.frames), static_cast<unsigned long long>(c.gaps),
            static_cast<unsigned long long>(c.dropped), r.cpu_percent, r.rss_kib, r.hwm_kib,
            r.daemon_alive ? "true" : "false", r.load_cpu_percent);
        if (r.loop.lines)
            std::fprintf(f,
                         "{\"status_lines\": %d, \"jitter_p99_us\": %.0f, \"jitter_max_us\": "
                         "%.0f, \"missed_ticks\": %llu, \"min_rate_hz\": %.1f}",
                         r.loop.lines, r.loop.jitter_p99_us, r.loop.jitter_max_us,
                         static_cast<unsigned long long>(r.loop.missed), r.loop.measured_rate_hz);
        else
            std::fprintf(f, "null");
        if (r.loggers.clients > 0) {
            const auto& l = r.loggers;
            std::fprintf(f,
                         ",\n     \"loggers\": {\"clients\": %d, \"failed_clients\": %d, "
                         "\"latency_us\": {\"p50\": %.1f, \"p99\": %.1f, \"p999\": %.1f, "
                         "\"max\": %.1f}, \"frames_per_client_per_s\": {\"mean\": %.1f, "
                         "\"min\": %.1f}, \"frames\": %llu, \"seq_gaps\": %llu, "
                         "\"frames_dropped\": %llu}",
                         l.clients, l.failed, l.p50_us, l.p99_us, l.p999_us, l.max_us, l.fps_mean,
                         l.fps_min, static_cast<unsigned long long>(l.frames),
                         static_cast<unsigned long long>(l.gaps),
                         static_cast<unsigned long long>(l.dropped));
        }
        std::fprintf(f,
                     ",\n     \"frame_bytes\": {\"clients_p50\": %u, \"clients_max\": %u, "
                     "\"loggers_p50\": %u, \"loggers_max\": %u}",
                     c.frame_bytes_p50, c.frame_bytes_max, r.loggers.frame_bytes_p50,
                     r.loggers.frame_bytes_max);
        std::fprintf(f, ", \"error\": %s}%s\n",
                     jsonString(r.error + (c.failed ? " " + c.first_error : "")).c_str(),
                     i + 1 < runs.size() ? "," : "");
    }
    std::fprintf(f, "  ]\n}\n");
    return std::fclose(f) == 0;
}

} // namespace handd::load
