// bench_dds [--runs N] [--seconds S] [--json FILE]: the age of each tick's joint states when a
// Cyclone subscriber on this host gets them through handd-dds, beside the age of the same
// ticks' frames at a direct EVERY_FRAME client; handd-dds's CPU. handd at 1 kHz, sim devices.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <dds/dds.h>
#include <unistd.h>

#include "clients/dds/bridge/publisher.hpp"
#include "handd/client.hpp"
#include "handd/subscriptions.hpp"
#include "sensor_msgs/msg/JointState.h"
#include "tests/dds/dds_loopback.hpp"
#include "tests/integration/daemon_process.hpp"

namespace {

using namespace handd;

std::int64_t wallNs() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::system_clock::now().time_since_epoch())
        .count();
}

struct Ages {
    std::mutex mutex;
    std::vector<double> us;
    std::atomic<bool> on{false};
    void add(std::int64_t stamp_ns) {
        const double age = static_cast<double>(wallNs() - stamp_ns) / 1e3;
        if (!on)
            return;
        std::lock_guard lock(mutex);
        us.push_back(age);
    }
};

// In Cyclone's receive thread, as the sample arrives: no wait-set wake-up in the figure.
void onJointStates(dds_entity_t reader, void* arg) {
    auto* ages = static_cast<Ages*>(arg);
    void* samples[64] = {};
    dds_sample_info_t infos[64];
    const dds_return_t n = dds_take(reader, samples, infos, 64, 64);
    for (int i = 0; i < n; ++i) {
        if (!infos[i].valid_data)
            continue;
        const auto* m = static_cast<const sensor_msgs_msg_dds__JointState_*>(samples[i]);
        ages->add(static_cast<std::int64_t>(m->header_.stamp_.sec_) * 1'000'000'000 +
                  m->header_.stamp_.nanosec_);
    }
    if (n > 0)
        dds_return_loan(reader, samples, n);
}

double cpuSeconds(pid_t pid) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
    std::string text((std::istreambuf_iterator<char>(in)), {});
    const auto close = text.rfind(')');
    std::istringstream fields(text.substr(close + 2));
    std::string skip;
    for (int i = 0; i < 11; ++i) // fields 3..13
        fields >> skip;
    double utime = 0, stime = 0;
    fields >> utime >> stime;
    return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

double percentile(std::vector<double> v, double p) {
    if (v.empty())
        return 0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

double median(std::vector<double> v) {
    return percentile(std::move(v), 0.5);
}

double loadAverage() {
    std::ifstream in("/proc/loadavg");
    double one = 0;
    in >> one;
    return one;
}

struct Run {
    double dds_p50 = 0, dds_p99 = 0, direct_p50 = 0, direct_p99 = 0, cpu_percent = 0;
    std::size_t dds_samples = 0, direct_samples = 0;
};

Run runOnce(testing::LoopbackDds& dds, const std::string& topics, double seconds) {
    const std::string socket = dds.dir() + "/bench.sock";
    testing::DaemonProcess daemon({"--listen", "unix:" + socket});
    Ages via_dds, direct;
    const dds_entity_t participant = dds_create_participant(dds.domain(), nullptr, nullptr);
    dds_qos_t* qos = dds::makeQos(dds::topicSpec(dds::TopicId::JointStates).qos);
    const dds_entity_t topic =
        dds_create_topic(participant, dds::topicDescriptor(dds::TopicId::JointStates),
                         "rt/bench/joint_states", qos, nullptr);
    dds_listener_t* listener = dds_create_listener(&via_dds);
    dds_lset_data_available(listener, onJointStates);
    dds_create_reader(participant, topic, qos, listener);
    dds_delete_listener(listener);
    dds_delete_qos(qos);
    testing::BridgeProcess bridge(
        dds.dir(), "domain_id = " + std::to_string(dds.domain()) +
                       "\nnamespace = \"bench\"\nconnect = \"unix:" + socket + "\"\n" + topics);
    std::atomic<bool> stop{false};
    std::thread reader([&] {
        client::Client c;
        client::Options o;
        o.client_name = "bench-direct";
        o.subscription = client::everyFrameSubscription();
        c.connect(daemon.unix(), o);
        v1::ServerMessage m;
        while (!stop && c.next(m, std::chrono::milliseconds(100)))
            if (m.has_frame())
                direct.add(m.frame().tick_wall_ns());
    });
    // Discovery and the first samples, then the window.
    via_dds.on = true;
    for (int i = 0; i < 1000; ++i) {
        {
            std::lock_guard lock(via_dds.mutex);
            if (!via_dds.us.empty())
                break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    {
        std::scoped_lock lock(via_dds.mutex, direct.mutex);
        via_dds.us.clear();
        direct.us.clear();
        via_dds.on = direct.on = true;
    }
    const double cpu0 = cpuSeconds(bridge.pid());
    const auto t0 = std::chrono::steady_clock::now();
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    const double cpu1 = cpuSeconds(bridge.pid());
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    via_dds.on = direct.on = false;
    stop = true;
    reader.join();
    dds_delete(participant);
    Run r;
    std::scoped_lock lock(via_dds.mutex, direct.mutex);
    r.dds_p50 = percentile(via_dds.us, 0.5);
    r.dds_p99 = percentile(via_dds.us, 0.99);
    r.direct_p50 = percentile(direct.us, 0.5);
    r.direct_p99 = percentile(direct.us, 0.99);
    r.dds_samples = via_dds.us.size();
    r.direct_samples = direct.us.size();
    r.cpu_percent = 100.0 * (cpu1 - cpu0) / elapsed;
    return r;
}

} // namespace

int main(int argc, char** argv) {
    int runs = 5;
    double seconds = 8;
    std::string json;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (std::strcmp(argv[i], "--runs") == 0)
            runs = std::max(1, std::atoi(argv[i + 1]));
        else if (std::strcmp(argv[i], "--seconds") == 0)
            seconds = std::max(1.0, std::atof(argv[i + 1]));
        else if (std::strcmp(argv[i], "--json") == 0)
            json = argv[i + 1];
    }
    testing::LoopbackDds dds;
    // The defaults (joint states at 100 Hz, TF 100, markers 30, contacts 100), then every
    // stream at every tick (a recorder's settings).
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"defaults", ""},
        {"every-tick",
         "[topics.joint_states]\nrate_hz = 0\n[topics.joint_states_measured]\nrate_hz = 0\n"
         "[topics.tf]\nrate_hz = 0\n[topics.markers]\nrate_hz = 0\n[topics.contacts]\n"
         "rate_hz = 0\n"}};
    std::ostringstream out;
    out << "{\"load_average_start\": " << loadAverage() << ", \"cases\": [";
    for (std::size_t c = 0; c < cases.size(); ++c) {
        std::vector<double> dp50, dp99, cp50, cp99, cpu;
        for (int r = 0; r < runs; ++r) {
            const Run run = runOnce(dds, cases[c].second, seconds);
            std::printf("%-10s run %d: DDS p50 %.0f us p99 %.0f us (%zu), direct p50 %.0f us p99 "
                        "%.0f us (%zu), handd-dds CPU %.1f %%\n",
                        cases[c].first.c_str(), r + 1, run.dds_p50, run.dds_p99, run.dds_samples,
                        run.direct_p50, run.direct_p99, run.direct_samples, run.cpu_percent);
            dp50.push_back(run.dds_p50);
            dp99.push_back(run.dds_p99);
            cp50.push_back(run.direct_p50);
            cp99.push_back(run.direct_p99);
            cpu.push_back(run.cpu_percent);
        }
        std::printf("%-10s medians of %d runs: DDS p50 %.0f us p99 %.0f us; direct p50 %.0f us "
                    "p99 %.0f us; DDS adds %.0f us at p99; handd-dds CPU %.1f %% of a core\n",
                    cases[c].first.c_str(), runs, median(dp50), median(dp99), median(cp50),
                    median(cp99), median(dp99) - median(cp99), median(cpu));
        out << (c ? ", " : "") << "{\"case\": \"" << cases[c].first << "\", \"runs\": " << runs
            << ", \"dds_p50_us\": " << median(dp50) << ", \"dds_p99_us\": " << median(dp99)
            << ", \"direct_p50_us\": " << median(cp50) << ", \"direct_p99_us\": " << median(cp99)
            << ", \"handd_dds_cpu_percent\": " << median(cpu) << "}";
    }
    out << "], \"load_average_end\": " << loadAverage() << "}\n";
    std::printf("load average (1 min): %s", out.str().c_str());
    if (!json.empty())
        std::ofstream(json) << out.str();
    return 0;
}
