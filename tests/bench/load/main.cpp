// handd_load: starts handd per run, drives N clients over TCP and Unix, prints and saves figures.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <csignal>
#include <netinet/in.h>
#include <sched.h>
#include <sys/socket.h>
#include <unistd.h>

#include "tests/bench/load/clients.hpp"
#include "tests/bench/load/daemon.hpp"
#include "tests/bench/load/report.hpp"
#include "tests/bench/load/scene.hpp"

namespace {

using namespace handd::load;

struct Args {
    std::string daemon, json;
    double rate = 1000, warmup = 1, duration = 3;
    std::vector<int> clients = {1, 16, 64, 256};
    std::vector<int> fork_clients = {16, 64};
    std::vector<std::string> transports = {"tcp", "unix"};
    std::string contents = "all";
    int repeat = 3; // runs per configuration; the table shows the median one (by p99)
    std::vector<std::string> placements = {"free", "pinned"};
    std::vector<std::string> daemon_args; // --daemon-arg, in order
    std::string delivery = "every";       // every | latest
    double max_rate_hz = 0;               // LATEST: at most this many frames a second
    bool paced = false;                   // LATEST: FrameRead after each read (pace_latest)
    int loggers = 0;                      // EVERY_FRAME clients beside every run's clients
    int latest_rcvbuf = 0;                // 0: the kernel's, as clients/lib by default
    std::string scenario = "demo";        // sim:SCENARIO of both devices
    int scene_objects = 0;                // > 0: a scene of this many objects (writeLargeScene)
    std::string preset;
};

const char* kUsage =
    "usage: handd_load --daemon PATH [--json PATH] [--rate HZ] [--warmup S] [--duration S]\n"
    "                  [--clients 1,16,64,256] [--fork-clients 16,64] [--transports tcp,unix]\n"
    "                  [--contents all|measured,corrected,sensors,objects,openxr]\n"
    "                  [--repeat N] [--placement free,pinned,daemon0]\n"
    "                  [--daemon-arg ARG]...\n"
    "Starts the daemon afresh for every run (EVERY_FRAME subscribers, loopback/Unix only),\n"
    "measures warm-up then duration seconds, and always stops the daemon it started.\n"
    "Each configuration runs --repeat times (default 3); the table shows the run with the\n"
    "median p99 latency, the JSON every run. Placement free leaves the daemon and the\n"
    "clients to the scheduler; pinned runs the daemon on CPU 0 and the clients on the\n"
    "other CPUs (needs 2 or more), as clients on other cores or hosts would be;\n"
    "daemon0 runs the daemon on CPU 0 and leaves the clients free, as CPUAffinity=0\n"
    "in the daemon's unit does beside local clients (not among the defaults).\n"
    "--daemon-arg adds one argument to every daemon's command line, e.g.\n"
    "--daemon-arg --config --daemon-arg FILE. Without a --config the daemon gets one that\n"
    "raises its admission limits to 4096 clients (all of the tool's come from 127.0.0.1).\n"
    "Delivery: [--delivery every|latest] [--max-rate HZ] (LATEST at most HZ frames a second,\n"
    "0: every tick) [--loggers N] (N more EVERY_FRAME clients in every run, reported apart)\n"
    "[--latest-rcvbuf BYTES] (SO_RCVBUF of LATEST TCP clients; default 0: the kernel's)\n"
    "--transports tls: TCP through the daemon's tls:// listener (a self-signed certificate\n"
    "made with the openssl CLI; epoll clients, EVERY_FRAME or unpaced LATEST).\n"
    "[--paced on|off] (LATEST clients say FrameRead after each read that held a frame, and\n"
    "the server writes the next only then: clients/lib's pace_latest; default off).\n"
    "Clients read every frame as it comes (no conflation of their own): the age measured is\n"
    "the server's and the scheduler's.\n"
    "Presets (options after one override it):\n"
    "  --preset lab-mix     64 forked LATEST renderers at 90 Hz + 4 forked EVERY_FRAME\n"
    "                       loggers, TCP, free placement, 5 runs\n"
    "  --preset latest-64   64 forked LATEST clients wanting every tick, TCP, free, 5 runs\n"
    "  --preset every-64    64 EVERY_FRAME clients in one epoll process, TCP, free, 5 runs\n"
    "  --preset latest-64-60hz  64 LATEST viewers at 60 Hz in one epoll process, TCP, free,\n"
    "                       5 runs (what the daemon spends on display-rate viewers)\n"
    "  --preset objects-10k 16 LATEST viewers at 60 Hz + 4 EVERY_FRAME loggers in one epoll\n"
    "                       process, TCP, free, 5 runs, a scene of 10,000 objects of which\n"
    "                       the hand rolls one (sim:roll-sphere), handview's contents\n"
    "                       (corrected,sensors,objects): frame bytes, drops\n"
    "Scene: [--scenario NAME] (sim:NAME for both devices, default demo) [--scene-objects N]\n"
    "(N > 0: the scenario's objects and static spheres out of reach, N in all, as --scene)\n";

// Sets what a preset stands for; the options after it on the command line still apply.
void applyPreset(Args& a, const std::string& name) {
    a.preset = name;
    a.transports = {"tcp"};
    a.placements = {"free"};
    a.repeat = 5;
    a.loggers = 0;
    a.max_rate_hz = 0;
    a.contents = "all";
    a.scenario = "demo";
    a.scene_objects = 0;
    if (name == "lab-mix") {
        a.clients = {};
        a.fork_clients = {64};
        a.delivery = "latest";
        a.max_rate_hz = 90;
        a.loggers = 4;
    } else if (name == "latest-64") {
        a.clients = {};
        a.fork_clients = {64};
        a.delivery = "latest";
    } else if (name == "every-64") {
        a.clients = {64};
        a.fork_clients = {};
        a.delivery = "every";
    } else if (name == "latest-64-60hz") {
        a.clients = {64};
        a.fork_clients = {};
        a.delivery = "latest";
        a.max_rate_hz = 60;
    } else if (name == "objects-10k") {
        a.clients = {16};
        a.fork_clients = {};
        a.delivery = "latest";
        a.max_rate_hz = 60;
        a.loggers = 4;
        a.scenario = "roll-sphere";
        a.scene_objects = 10'000;
        a.contents = "corrected,sensors,objects"; // handview's (clients/handview/stream)
    } else {
        throw std::invalid_argument("unknown preset " + name +
                                    " (lab-mix, latest-64, every-64, latest-64-60hz, "
                                    "objects-10k)");
    }
}

std::vector<std::string> split(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream in(s);
    for (std::string item; std::getline(in, item, ',');)
        if (!item.empty())
            out.push_back(item);
    return out;
}

std::vector<int> splitInts(const std::string& s) {
    std::vector<int> out;
    for (const auto& item : split(s)) {
        const int n = std::stoi(item);
        if (n < 1 || n > 1024)
            throw std::invalid_argument("client count out of 1..1024: " + item);
        out.push_back(n);
    }
    return out;
}

std::vector<int> contentIds(const std::string& s) {
    if (s == "all")
        return {};
    const char* names[] = {"measured", "corrected", "sensors", "objects", "openxr"};
    std::vector<int> out;
    for (const auto& item : split(s)) {
        int id = 0;
        for (int i = 0; i < 5; ++i)
            if (item == names[i])
                id = i + 1;
        if (!id)
            throw std::invalid_argument("unknown content: " + item);
        out.push_back(id);
    }
    return out;
}

Args parse(int argc, char** argv) {
    Args a;
    for (int i = 1; i < argc; ++i) {
        const std::string k = argv[i];
        if (k == "--help" || k == "-h") {
            std::fputs(kUsage, stdout);
            std::exit(0);
        }
        if (i + 1 >= argc)
            throw std::invalid_argument(k + " needs a value");
        const std::string v = argv[++i];
        if (k == "--daemon")
            a.daemon = v;
        else if (k == "--json")
            a.json = v;
        else if (k == "--rate")
            a.rate = std::stod(v);
        else if (k == "--warmup")
            a.warmup = std::stod(v);
        else if (k == "--duration")
            a.duration = std::stod(v);
        else if (k == "--clients")
            a.clients = splitInts(v);
        else if (k == "--fork-clients")
            a.fork_clients = v == "none" ? std::vector<int>{} : splitInts(v);
        else if (k == "--transports")
            a.transports = split(v);
        else if (k == "--contents")
            a.contents = v;
        else if (k == "--repeat")
            a.repeat = std::stoi(v);
        else if (k == "--placement")
            a.placements = split(v);
        else if (k == "--daemon-arg")
            a.daemon_args.push_back(v);
        else if (k == "--preset")
            applyPreset(a, v);
        else if (k == "--delivery")
            a.delivery = v;
        else if (k == "--max-rate")
            a.max_rate_hz = std::stod(v);
        else if (k == "--loggers")
            a.loggers = std::stoi(v);
        else if (k == "--scenario")
            a.scenario = v;
        else if (k == "--scene-objects")
            a.scene_objects = std::stoi(v);
        else if (k == "--latest-rcvbuf")
            a.latest_rcvbuf = std::stoi(v);
        else if (k == "--paced") {
            if (v != "on" && v != "off")
                throw std::invalid_argument("--paced takes on or off, not " + v);
            a.paced = v == "on";
        } else
            throw std::invalid_argument("unknown option " + k);
    }
    if (a.daemon.empty())
        throw std::invalid_argument("--daemon PATH is required");
    if (a.repeat < 1 || a.repeat > 20)
        throw std::invalid_argument("--repeat 1..20");
    if (!(a.warmup >= 0 && a.warmup <= 60 && a.duration > 0 && a.duration <= 600))
        throw std::invalid_argument("--warmup 0..60 and --duration 0..600 seconds");
    contentIds(a.contents);
    if (a.delivery != "every" && a.delivery != "latest")
        throw std::invalid_argument("--delivery takes every or latest, not " + a.delivery);
    if (!(a.max_rate_hz >= 0 && a.max_rate_hz <= 100'000))
        throw std::invalid_argument("--max-rate 0..100000");
    if (a.scene_objects < 0 || a.scene_objects > 16'384)
        throw std::invalid_argument("--scene-objects 0..16384");
    if (a.loggers < 0 || a.loggers > 256 || a.latest_rcvbuf < 0)
        throw std::invalid_argument("--loggers 0..256, --latest-rcvbuf >= 0");
    for (const auto& p : a.placements)
        if (p != "free" && p != "pinned" && p != "daemon0")
            throw std::invalid_argument("--placement takes free, pinned and/or daemon0, not " + p);
    if (::sysconf(_SC_NPROCESSORS_ONLN) < 2) {
        std::erase(a.placements, std::string("pinned"));
        std::erase(a.placements, std::string("daemon0"));
    }
    if (a.placements.empty())
        throw std::invalid_argument("--placement pinned and daemon0 need 2 or more CPUs");
    return a;
}

// A free loopback port: bound to 0, read back, released for the daemon to take.
std::uint16_t freePort() {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in sa{};
    sa.sin_family = AF_INET;
    sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof(sa);
    ::bind(fd, reinterpret_cast<sockaddr*>(&sa), sizeof(sa));
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&sa), &len);
    ::close(fd);
    return ntohs(sa.sin_port);
}

// The first three fields of /proc/loadavg: what else ran on the machine.
std::string loadAverage() {
    std::ifstream in("/proc/loadavg");
    std::string one, five, fifteen;
    in >> one >> five >> fifteen;
    return one + " " + five + " " + fifteen;
}

struct Sampler {
    Daemon* daemon;
    double cpu0 = 0;
    std::int64_t t0 = 0;
};

void onWindowStart(void* p) {
    auto* s = static_cast<Sampler*>(p);
    s->t0 = monotonicNs();
    s->cpu0 = s->daemon->cpuSeconds();
    s->daemon->markWindowStart();
}

// Pinned: the daemon on CPU 0, this process (and the clients it forks) on the others, for
// the length of one run.
class Placement {
public:
    explicit Placement(bool pinned) {
        if (!pinned)
            return;
        ::sched_getaffinity(0, sizeof(saved_), &saved_);
        cpu_set_t others;
        CPU_ZERO(&others);
        for (long c = 1; c < ::sysconf(_SC_NPROCESSORS_ONLN); ++c)
            CPU_SET(c, &others);
        pinned_ = ::sched_setaffinity(0, sizeof(others), &others) == 0;
    }
    ~Placement() {
        if (pinned_)
            ::sched_setaffinity(0, sizeof(saved_), &saved_);
    }
    Placement(const Placement&) = delete;
    Placement& operator=(const Placement&) = delete;

private:
    cpu_set_t saved_{};
    bool pinned_ = false;
};

RunResult runOne(const Args& a, const std::string& dir, const std::string& transport,
                 const std::string& mode, const std::string& placement, int clients) {
    RunResult r;
    r.transport = transport;
    r.mode = mode;
    r.placement = placement;
    r.delivery = a.delivery;
    r.max_rate_hz = a.delivery == "latest" ? a.max_rate_hz : 0;
    r.paced = a.delivery == "latest" && a.paced;
    const bool pinned = placement == "pinned"; // the clients too, on the other CPUs
    r.clients.clients = clients;
    DaemonConfig dc;
    dc.path = a.daemon;
    dc.port = freePort();
    if (transport == "tls")
        dc.tls_port = freePort();
    dc.unix_path = dir + "/handd.sock";
    dc.log_path = dir + "/handd-" + transport + "-" + mode + "-" + placement + "-" +
                  std::to_string(clients) + ".log";
    dc.rate_hz = a.rate;
    dc.lifetime_s = a.warmup + a.duration + 20; // ends itself even if we are killed -9
    dc.cpu = pinned || placement == "daemon0" ? 0 : -1;
    dc.extra_args = a.daemon_args;
    dc.scenario = a.scenario;
    if (a.scene_objects > 0)
        dc.scene = dir + "/scene.toml";
    std::filesystem::remove(dc.unix_path);
    try {
        Daemon daemon(dc);
        daemon.start();
        Placement place(pinned);
        ClientPlan plan;
        plan.clients = clients;
        plan.delivery = Delivery{a.delivery == "every", a.max_rate_hz, r.paced};
        plan.loggers = a.loggers;
        plan.latest_rcvbuf = a.latest_rcvbuf;
        // A frame with every object of a large scene (a session's first) may be over 1 MB.
        plan.max_message_bytes = std::size_t{8} << 20;
        plan.contents = contentIds(a.contents);
        plan.target.unix_socket = transport == "unix";
        plan.target.tls = transport == "tls";
        if (plan.target.tls && (mode != "epoll" || r.paced))
            throw std::runtime_error("tls: epoll clients, unpaced, only");
        plan.target.port = plan.target.tls ? dc.tls_port : dc.port;
        plan.target.path = dc.unix_path;
        Window w;
        w.start_ns = monotonicNs() + static_cast<std::int64_t>(a.warmup * 1e9);
        w.end_ns = w.start_ns + static_cast<std::int64_t>(a.duration * 1e9);
        Sampler sampler{&daemon};
        double load_cpu_s = 0;
        auto stats = mode == "fork" ? runForked(plan, w, dir, onWindowStart, &sampler, load_cpu_s)
                                    : runEpoll(plan, w, onWindowStart, &sampler, load_cpu_s);
        const double elapsed = static_cast<double>(monotonicNs() - sampler.t0) / 1e9;
        r.load_cpu_percent = 100.0 * load_cpu_s / a.duration;
        r.daemon_alive = daemon.alive();
        if (r.daemon_alive) {
            r.cpu_percent = 100.0 * (daemon.cpuSeconds() - sampler.cpu0) / elapsed;
            daemon.memory(r.rss_kib, r.hwm_kib);
        }
        r.loop = daemon.loopFigures();
        r.window_s = a.duration;
        std::vector<ClientStats> loggers(stats.begin() + plan.clients, stats.end());
        stats.resize(static_cast<std::size_t>(plan.clients));
        r.clients = summarise(stats, a.duration);
        if (!loggers.empty())
            r.loggers = summarise(loggers, a.duration);
    } catch (const std::exception& e) {
        r.error = e.what();
    }
    return r;
}

} // namespace

int main(int argc, char** argv) {
    Args a;
    try {
        a = parse(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "handd_load: %s\n%s", e.what(), kUsage);
        return 2;
    }
    std::signal(SIGPIPE, SIG_IGN);
    char tmpl[] = "/tmp/handd_load.XXXXXX";
    if (!::mkdtemp(tmpl)) {
        std::perror("mkdtemp");
        return 1;
    }
    const std::string dir = tmpl;
    const std::string loadavg_start = loadAverage();
    // The admission limits (32 sessions per address, 192 over TCP) would refuse the tool's
    // own clients, which all come from 127.0.0.1: raised, unless a --config of the user's
    // says otherwise.
    if (std::find(a.daemon_args.begin(), a.daemon_args.end(), "--config") == a.daemon_args.end()) {
        const std::string limits = dir + "/limits.toml";
        std::ofstream out(limits);
        out << "[server]\nmax_clients = 4096\nmax_tcp_clients = 4096\n"
               "max_unix_clients = 4096\nmax_clients_per_peer = 4096\n";
        if (std::find(a.transports.begin(), a.transports.end(), "tls") != a.transports.end()) {
            const std::string make = "openssl req -x509 -newkey ec -pkeyopt "
                                     "ec_paramgen_curve:prime256v1 -nodes -days 2 -subj "
                                     "/CN=localhost -keyout " +
                                     dir + "/key.pem -out " + dir + "/cert.pem 2>/dev/null";
            if (std::system(make.c_str()) != 0) {
                std::fprintf(stderr, "handd_load: %s failed\n", make.c_str());
                return 1;
            }
            out << "tls_cert = \"cert.pem\"\ntls_key = \"key.pem\"\n";
        }
        a.daemon_args.insert(a.daemon_args.begin(), {"--config", limits});
    }
    if (a.scene_objects > 0) {
        try {
            writeLargeScene(dir + "/scene.toml", a.scenario, a.scene_objects);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "handd_load: %s\n", e.what());
            return 1;
        }
    }
    // On a shared machine one run can be an outlier either way: each configuration runs
    // a.repeat times and the run with the median p99 stands for it.
    std::vector<RunResult> runs, every_run;
    std::vector<std::vector<RunResult>> spreads;
    auto measure = [&](const std::string& transport, const std::string& mode,
                       const std::string& placement, int n) {
        std::vector<RunResult> reps;
        for (int k = 0; k < a.repeat; ++k) {
            std::fprintf(stderr, "run: %s %s %s %d clients (%d/%d)\n", transport.c_str(),
                         mode.c_str(), placement.c_str(), n, k + 1, a.repeat);
            reps.push_back(runOne(a, dir, transport, mode, placement, n));
            every_run.push_back(reps.back());
        }
        std::sort(reps.begin(), reps.end(), [](const RunResult& x, const RunResult& y) {
            return x.clients.p99_us < y.clients.p99_us;
        });
        runs.push_back(reps[reps.size() / 2]);
        spreads.push_back(std::move(reps));
    };
    for (const auto& placement : a.placements) {
        for (const auto& transport : a.transports)
            for (int n : a.clients)
                measure(transport, "epoll", placement, n);
        for (int n : a.fork_clients)
            measure("tcp", "fork", placement, n);
    }
    std::printf("handd_load: %g Hz, warm-up %g s, measured %g s per run, contents %s, %ld cores, "
                "median of %d runs%s%s\n",
                a.rate, a.warmup, a.duration, a.contents.c_str(), ::sysconf(_SC_NPROCESSORS_ONLN),
                a.repeat, a.preset.empty() ? "" : ", preset ", a.preset.c_str());
    printTable(runs);
    for (const auto& reps : spreads)
        printSpread(reps);
    printGoals(runs);
    RunSettings st{a.rate,
                   a.warmup,
                   a.duration,
                   a.contents,
                   static_cast<int>(::sysconf(_SC_NPROCESSORS_ONLN)),
                   a.preset,
                   a.repeat,
                   loadavg_start,
                   loadAverage()};
    std::printf("load average (/proc/loadavg) before: %s, after: %s\n", st.loadavg_start.c_str(),
                st.loadavg_end.c_str());
    if (!a.json.empty() && !writeJson(a.json, st, every_run)) {
        std::fprintf(stderr, "handd_load: cannot write %s\n", a.json.c_str());
        return 1;
    }
    std::fprintf(stderr, "daemon logs kept in %s\n", dir.c_str());
    for (const auto& r : every_run)
        if (!r.error.empty())
            return 1;
    return 0;
}
