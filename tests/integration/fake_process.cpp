// Starts the real handd-fake with --control, reads its pty paths, and sends it control lines.
#include "tests/integration/fake_process.hpp"
#include "tests/integration/daemon_process.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>

#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace handd::testing {

namespace {

// Lines of `fd` until `count` have arrived or `timeout_ms` passed.
std::vector<std::string> readLines(int fd, std::size_t count, int timeout_ms) {
    std::vector<std::string> lines;
    std::string partial;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (lines.size() < count && std::chrono::steady_clock::now() < deadline) {
        pollfd p{fd, POLLIN, 0};
        if (poll(&p, 1, 50) <= 0)
            continue;
        char buffer[256];
        const ssize_t n = read(fd, buffer, sizeof buffer);
        if (n <= 0)
            break;
        partial.append(buffer, static_cast<std::size_t>(n));
        for (auto nl = partial.find('\n'); nl != std::string::npos; nl = partial.find('\n')) {
            lines.push_back(partial.substr(0, nl));
            partial.erase(0, nl + 1);
        }
    }
    return lines;
}

} // namespace

FakeProcess::FakeProcess(std::vector<std::string> args) {
    char tmpl[] = "/tmp/handd-fake-it-XXXXXX";
    if (mkdtemp(tmpl) == nullptr)
        throw std::runtime_error("mkdtemp failed");
    dir_ = tmpl;
    std::size_t devices = 0;
    for (const auto& a : args)
        if (a == "--cyberglove" || a == "--5dt" || a == "--flock" || a == "--fastrak" ||
            a.rfind("--cyberglove=", 0) == 0 || a.rfind("--5dt=", 0) == 0 ||
            a.rfind("--flock=", 0) == 0 || a.rfind("--fastrak=", 0) == 0)
            ++devices;
        else if (a.rfind("--cybergloves=", 0) == 0) // beside --cyberglove: the gloves after it
            devices += static_cast<std::size_t>(std::stoi(a.substr(14)) - 1);
    args.insert(args.begin(), {HANDD_FAKE_BIN, "--control", "--dir", dir_});
    int in[2], out[2];
    if (pipe(in) != 0 || pipe(out) != 0)
        throw std::runtime_error("pipe failed");
    const std::string log = dir_ + "/fake.log";
    pid_ = fork();
    if (pid_ == 0) {
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        dup2(in[0], 0);
        dup2(out[1], 1);
        if (FILE* f = std::fopen(log.c_str(), "w"))
            dup2(fileno(f), 2);
        close(in[1]);
        close(out[0]);
        execChild(std::move(args));
    }
    close(in[0]);
    close(out[1]);
    stdin_fd_ = in[1];
    for (const std::string& line : readLines(out[0], devices, 10'000)) {
        std::istringstream words(line);
        std::string name, path;
        if (words >> name >> path)
            paths_[name] = path;
    }
    close(out[0]);
    if (paths_.size() != devices) {
        const std::string what = "handd-fake did not print its " + std::to_string(devices) +
                                 " device paths: " + this->log();
        kill(pid_, SIGKILL);
        waitpid(pid_, nullptr, 0);
        pid_ = -1;
        throw std::runtime_error(what);
    }
}

FakeProcess::~FakeProcess() {
    if (pid_ > 0) {
        send("quit");
        close(stdin_fd_);
        int status = 0;
        for (int i = 0; i < 100 && waitpid(pid_, &status, WNOHANG) == 0; ++i)
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        if (waitpid(pid_, &status, WNOHANG) == 0) {
            kill(pid_, SIGKILL);
            waitpid(pid_, &status, 0);
        }
    }
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
}

const std::string& FakeProcess::path(const std::string& name) const {
    const auto it = paths_.find(name);
    if (it == paths_.end())
        throw std::runtime_error("handd-fake has no device " + name);
    return it->second;
}

void FakeProcess::send(const std::string& line) {
    const std::string text = line + "\n";
    if (write(stdin_fd_, text.data(), text.size()) != static_cast<ssize_t>(text.size()))
        throw std::runtime_error("handd-fake's stdin is closed");
}

std::string FakeProcess::log() const {
    std::ifstream in(dir_ + "/fake.log");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

} // namespace handd::testing
