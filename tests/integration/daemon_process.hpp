// Starts the real handd on a free port and a temporary Unix socket, stops it at the end.
#pragma once

#include <string>
#include <vector>

#include <sys/types.h>

namespace handd::testing {

class DaemonProcess {
public:
    // Writes a two-object scene, starts handd with it (unless `extra_args` has a --scene) and
    // waits until it accepts. The devices are sim:roll-sphere unless `extra_args` has --glove
    // / --tracker.
    explicit DaemonProcess(std::vector<std::string> extra_args = {});
    ~DaemonProcess();
    DaemonProcess(const DaemonProcess&) = delete;
    DaemonProcess& operator=(const DaemonProcess&) = delete;

    std::string tcp() const { return "tcp://127.0.0.1:" + std::to_string(port_); }
    std::string unix() const { return "unix:" + socket_; }
    const std::string& dir() const { return dir_; }
    std::string log() const; // what handd wrote to stderr/stdout
    pid_t pid() const { return pid_; }
    // Sends `signal`, waits up to 10 s for the exit and returns the wait status (-1: it did
    // not exit, and was killed).
    int terminate(int signal);
    int port() const { return port_; }
    const std::string& socketPath() const { return socket_; }

private:
    // Starts handd on port_ and waits until it accepts; throws when it exits or does not.
    void launch(std::vector<std::string> extra_args);

    std::string dir_, socket_;
    int port_ = 0;
    pid_t pid_ = -1;
};

// Sends `signal` to the child `pid` and reaps it, or SIGKILLs and reaps it when it has not
// exited within `wait_ms`. Returns its wait status, -1 when it had to be killed (or `pid` was
// none); `pid` is -1 afterwards. Every test's process wrapper ends its child with it.
int stopChild(pid_t& pid, int signal, int wait_ms);

// In a forked child: runs `args` (args[0] the binary's path); exits 127 if it cannot.
[[noreturn]] void execChild(std::vector<std::string> args);

// Runs a command, returns its stdout; `status` gets the exit status.
std::string runCommand(const std::string& command, int& status);

} // namespace handd::testing
