// The tests' OpenXR application (app/) run as a child process and driven line by line.
#include "tests/openxr/xr_app_process.hpp"

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <sys/wait.h>
#include <unistd.h>

namespace handd::openxr::test {

void useTestRuntime(const std::string& config, const std::string& validation_report) {
    setenv("XR_RUNTIME_JSON", HANDD_TEST_RUNTIME_JSON, 1);
    // The build's manifest, or (install_check.cmake) an installed one.
    const char* installed = std::getenv("HANDD_TEST_LAYER_MANIFEST_DIR");
    const std::string manifests = installed != nullptr ? installed : HANDD_LAYER_MANIFEST_DIR;
    setenv("XR_API_LAYER_PATH", (manifests + ":" + HANDD_CORE_VALIDATION_DIR).c_str(), 1);
    setenv("XR_ENABLE_API_LAYERS",
           "XR_APILAYER_LUNARG_core_validation:XR_APILAYER_handd_hand_tracking", 1);
    setenv("HANDD_OPENXR_CONFIG", config.c_str(), 1);
    setenv("XR_CORE_VALIDATION_EXPORT_TYPE", "text", 1);
    setenv("XR_CORE_VALIDATION_FILE_NAME", validation_report.c_str(), 1);
    // The tests' layers only: none of the host's implicit layers, handd's installed one too.
    setenv("HANDD_OPENXR_LAYER_DISABLE", "1", 1);
    unsetenv("HANDD_OPENXR_LAYER");
}

std::string validationReport(const std::string& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

XrAppProcess::XrAppProcess(bool hands, bool convert, bool begin) {
    int down[2], up[2];
    if (pipe(down) != 0 || pipe(up) != 0)
        throw std::runtime_error("pipe failed");
    pid_ = fork();
    if (pid_ == 0) {
        dup2(down[0], 0);
        dup2(up[1], 1);
        close(down[1]);
        close(up[0]);
        // The loader's own leaks are not the layer's (lsan.supp); a sanitizer build only.
        setenv("LSAN_OPTIONS", "suppressions=" HANDD_TEST_LSAN_SUPPRESSIONS ":print_suppressions=0",
               1);
        execl(HANDD_TEST_XR_APP, HANDD_TEST_XR_APP,
              !hands    ? "nohands"
              : convert ? "hands"
                        : "hands-noconvert",
              begin ? "begun" : "unbegun", static_cast<char*>(nullptr));
        _exit(127);
    }
    close(down[0]);
    close(up[1]);
    to_ = down[1];
    from_ = fdopen(up[0], "r");
    const std::string said = ask("");
    if (said != "ready")
        throw std::runtime_error("the OpenXR app: " + said);
}

XrAppProcess::~XrAppProcess() {
    if (pid_ > 0) {
        kill(pid_, SIGKILL);
        waitpid(pid_, nullptr, 0);
    }
    if (to_ >= 0)
        close(to_);
    if (from_ != nullptr)
        std::fclose(from_);
}

std::string XrAppProcess::ask(const std::string& command) {
    if (!command.empty()) {
        const std::string line = command + "\n";
        if (write(to_, line.data(), line.size()) != static_cast<ssize_t>(line.size()))
            throw std::runtime_error("the OpenXR app is gone (" + command + ")");
    }
    std::string answer;
    for (int c = std::fgetc(from_); c != EOF && c != '\n'; c = std::fgetc(from_))
        answer.push_back(static_cast<char>(c));
    if (answer.rfind("error", 0) == 0 || answer.empty())
        throw std::runtime_error("the OpenXR app (" + command +
                                 "): " + (answer.empty() ? "no answer" : answer));
    return answer;
}

bool XrAppProcess::supportsHandTracking() {
    return ask("props") == "1";
}

XrTime XrAppProcess::xrTime(std::int64_t monotonic_ns) {
    return std::stoll(ask("xrtime " + std::to_string(monotonic_ns)));
}

XrTime XrAppProcess::now() {
    return std::stoll(ask("now"));
}

XrResult XrAppProcess::locate(XrHandEXT hand, const std::string& base, XrTime time, Located& out) {
    std::istringstream in(ask(std::string("locate ") +
                              (hand == XR_HAND_LEFT_EXT ? "left " : "right ") + base + " " +
                              std::to_string(time)));
    int result = 0, active = 0;
    in >> result >> active;
    out.active = active != 0;
    for (XrHandJointLocationEXT& j : out.joints) {
        std::uint64_t flags = 0;
        in >> flags >> j.pose.position.x >> j.pose.position.y >> j.pose.position.z >>
            j.pose.orientation.x >> j.pose.orientation.y >> j.pose.orientation.z >>
            j.pose.orientation.w >> j.radius;
        j.locationFlags = flags;
    }
    if (!in)
        throw std::runtime_error("the OpenXR app: a short locate answer");
    return static_cast<XrResult>(result);
}

Rigid XrAppProcess::locateSpace(const std::string& space, const std::string& base, XrTime time) {
    std::istringstream in(ask("space " + space + " " + base + " " + std::to_string(time)));
    XrPosef p{};
    in >> p.position.x >> p.position.y >> p.position.z >> p.orientation.x >> p.orientation.y >>
        p.orientation.z >> p.orientation.w;
    return fromXr(p);
}

XrResult XrAppProcess::procAddr(const std::string& name) {
    return static_cast<XrResult>(std::stoi(ask("procaddr " + name)));
}

XrSessionState XrAppProcess::sessionState() {
    return static_cast<XrSessionState>(std::stoi(ask("state")));
}

XrSessionState XrAppProcess::requestExit() {
    return static_cast<XrSessionState>(std::stoi(ask("exit")));
}

int XrAppProcess::finish() {
    const std::string said = ask("quit");
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    if (said != "bye")
        return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

} // namespace handd::openxr::test
