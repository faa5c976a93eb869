// Starting and stopping handd on sim:SCENARIO for the client tests.
#include "tests/clients/scenario_daemon.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include "handd/client.hpp"
#include "tests/integration/daemon_process.hpp"
#include "tests/unit/harness/listen_port.hpp"

namespace handd::testing {

int freeTcpPort() {
    return listenPort();
}

ScenarioDaemon::ScenarioDaemon(const std::string& scenario, int port,
                               const std::vector<std::string>& extra_args)
    : port_(port == 0 ? freeTcpPort() : port) {
    char tmpl[] = "/tmp/handd-view-XXXXXX.log";
    const int fd = mkstemps(tmpl, 4);
    if (fd < 0)
        throw std::runtime_error("mkstemps failed");
    close(fd);
    log_ = tmpl;
    std::vector<std::string> args = {HANDD_BIN,         "--listen",  tcp(),
                                     "--rate",          "1000",      "--glove",
                                     "sim:" + scenario, "--tracker", "sim:" + scenario};
    args.insert(args.end(), extra_args.begin(), extra_args.end());
    pid_ = fork();
    if (pid_ == 0) {
        FILE* f = std::fopen(log_.c_str(), "w");
        if (f != nullptr) {
            dup2(fileno(f), 1);
            dup2(fileno(f), 2);
        }
        handd::testing::execChild(std::move(args));
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    for (;;) {
        try {
            client::Client c;
            c.connect(tcp());
            return;
        } catch (const std::exception&) {
            int status = 0;
            if (std::chrono::steady_clock::now() > deadline ||
                waitpid(pid_, &status, WNOHANG) == pid_) {
                std::ifstream in(log_);
                std::stringstream s;
                s << in.rdbuf();
                stop();
                throw std::runtime_error("handd did not start: " + s.str());
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
    }
}

void ScenarioDaemon::stop() {
    handd::testing::stopChild(pid_, SIGTERM, 5000);
}

ScenarioDaemon::~ScenarioDaemon() {
    stop();
    std::remove(log_.c_str());
}

} // namespace handd::testing
