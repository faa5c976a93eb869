// Starts and stops the real handd for the socket tests.
#include "tests/integration/daemon_process.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>

#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include "handd/client.hpp"
#include "tests/unit/harness/listen_port.hpp"

namespace handd::testing {

namespace {

constexpr const char* kScene = R"([[object]]
id = 1
shape = "sphere"
radius = 0.04
position = [0.0, 0.12, 0.05]
orientation = [1.0, 0.0, 0.0, 0.0]

[[object]]
id = 2
shape = "box"
half_extents = [0.02, 0.03, 0.04]
position = [0.3, 0.0, 0.0]
mu_max = 0.8
)";

} // namespace

DaemonProcess::DaemonProcess(std::vector<std::string> extra_args) {
    char tmpl[] = "/tmp/handd-it-XXXXXX";
    if (mkdtemp(tmpl) == nullptr)
        throw std::runtime_error("mkdtemp failed");
    dir_ = tmpl;
    socket_ = dir_ + "/handd.sock";
    std::ofstream(dir_ + "/scene.toml") << kScene;
    // A port that another test took between listenPort()'s check and handd's bind: again on
    // another.
    for (int attempt = 1;; ++attempt) {
        port_ = listenPort();
        try {
            launch(extra_args);
            return;
        } catch (const std::runtime_error& e) {
            if (attempt == 5 ||
                std::string(e.what()).find("Address already in use") == std::string::npos) {
                throw;
            }
        }
    }
}

void DaemonProcess::launch(std::vector<std::string> extra_args) {

    std::vector<std::string> args = {
        HANDD_BIN,  "--listen",        "tcp://127.0.0.1:" + std::to_string(port_),
        "--listen", "unix:" + socket_, "--mode",
        "coupled"};
    // The simulated devices, 1 kHz and the two-object scene unless the test names its own.
    auto given = [&](const char* flag) {
        return std::find(extra_args.begin(), extra_args.end(), flag) != extra_args.end();
    };
    if (!given("--scene"))
        args.insert(args.end(), {"--scene", dir_ + "/scene.toml"});
    if (!given("--rate"))
        args.insert(args.end(), {"--rate", "1000"});
    // A config of [[hand]] tables names every hand's devices: no single-hand flag beside it.
    const auto config = std::find(extra_args.begin(), extra_args.end(), "--config");
    bool hand_tables = false;
    if (config != extra_args.end() && config + 1 != extra_args.end()) {
        std::ifstream in(*(config + 1));
        const std::string text((std::istreambuf_iterator<char>(in)), {});
        hand_tables = text.find("[[hand]]") != std::string::npos;
    }
    if (!given("--glove") && !hand_tables)
        args.insert(args.end(), {"--glove", "sim:roll-sphere"});
    if (!given("--tracker") && !hand_tables)
        args.insert(args.end(), {"--tracker", "sim:roll-sphere"});
    args.insert(args.end(), extra_args.begin(), extra_args.end());
    const std::string log = dir_ + "/handd.log";
    pid_ = fork();
    if (pid_ == 0) {
        // A test killed by its timeout must not leave its daemon running.
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        FILE* f = std::fopen(log.c_str(), "w");
        if (f != nullptr) {
            dup2(fileno(f), 1);
            dup2(fileno(f), 2);
        }
        execChild(std::move(args));
    }
    // Ready when both endpoints answer a handshake.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    for (;;) {
        try {
            client::Client a, b;
            try {
                a.connect(tcp());
            } catch (const std::runtime_error& e) {
                // A daemon that asks every TCP client for its read token answers: it is up.
                if (std::string(e.what()).find("said goodbye") == std::string::npos)
                    throw;
            }
            b.connect(unix());
            return;
        } catch (const std::exception&) {
            int status = 0;
            if (waitpid(pid_, &status, WNOHANG) == pid_) {
                pid_ = -1;
                throw std::runtime_error("handd exited at start: " + this->log());
            }
            if (std::chrono::steady_clock::now() > deadline) {
                // The destructor does not run for a constructor that throws.
                kill(pid_, SIGKILL);
                waitpid(pid_, &status, 0);
                pid_ = -1;
                throw std::runtime_error("handd did not accept within 10 s: " + this->log());
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
    }
}

DaemonProcess::~DaemonProcess() {
    stopChild(pid_, SIGTERM, 5000);
    std::error_code ignored;
    std::remove((dir_ + "/scene.toml").c_str());
    std::remove((dir_ + "/handd.log").c_str());
    std::remove(socket_.c_str());
    rmdir(dir_.c_str());
}

int DaemonProcess::terminate(int signal) {
    return stopChild(pid_, signal, 10000);
}

void execChild(std::vector<std::string> args) {
    std::vector<char*> argv;
    for (auto& a : args)
        argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
}

int stopChild(pid_t& pid, int signal, int wait_ms) {
    if (pid <= 0)
        return -1;
    kill(pid, signal);
    int status = 0;
    for (int waited = 0; waited < wait_ms; waited += 50) {
        if (waitpid(pid, &status, WNOHANG) == pid) {
            pid = -1;
            return status;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    pid = -1;
    return -1;
}

std::string DaemonProcess::log() const {
    std::ifstream in(dir_ + "/handd.log");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string runCommand(const std::string& command, int& status) {
    FILE* p = popen(command.c_str(), "r");
    if (p == nullptr)
        throw std::runtime_error("popen failed: " + command);
    std::string out;
    std::array<char, 65536> buf{};
    std::size_t n = 0;
    while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0)
        out.append(buf.data(), n);
    status = pclose(p);
    return out;
}

} // namespace handd::testing
