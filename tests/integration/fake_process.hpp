// Starts the real handd-fake with --control, reads its pty paths, and sends it control lines.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <sys/types.h>

namespace handd::testing {

class FakeProcess {
public:
    // `args`: the devices and motions (e.g. {"--cyberglove", "--flock"}); --control and a
    // --dir of its own are added. Waits until every device has printed its path.
    explicit FakeProcess(std::vector<std::string> args);
    ~FakeProcess();
    FakeProcess(const FakeProcess&) = delete;
    FakeProcess& operator=(const FakeProcess&) = delete;

    // The link handd opens for device `name` ("cyberglove", "flock", "5dt", "fastrak").
    const std::string& path(const std::string& name) const;
    // One control line ("cyberglove set 3 200", "unplug flock"); handd-fake acts on it
    // within its 2 ms poll.
    void send(const std::string& line);
    std::string log() const;                        // handd-fake's stderr
    const std::string& dir() const { return dir_; } // the links' folder, removed at the end

private:
    std::string dir_;
    std::map<std::string, std::string> paths_;
    pid_t pid_ = -1;
    int stdin_fd_ = -1;
};

} // namespace handd::testing
