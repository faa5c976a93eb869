// The server's Welcome builds against its Controls: a stuck build does not hold a Control up.
// links: handd_server handd_client handd_wire
#include <atomic>
#include <chrono>
#include <filesystem>
#include <future>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>
#include <unistd.h>

#include "daemon/server/server.hpp"
#include "handd/client.hpp"

using namespace handd;
using namespace std::chrono_literals;

namespace {

// The daemon's side: once `hold` is set, a Welcome build waits until `release`.
struct HeldWelcomes {
    std::atomic<bool> hold{false};
    std::promise<void> release_promise;
    std::shared_future<void> released{release_promise.get_future().share()};
    std::atomic<int> builds{0}, controls{0};
    std::once_flag released_once;
    void release() {
        std::call_once(released_once, [this] { release_promise.set_value(); });
    }
    server::DaemonHooks hooks() {
        return {[this] {
                    ++builds;
                    if (hold)
                        released.wait();
                    v1::Welcome w;
                    w.set_protocol_major(1);
                    w.set_tick_rate_hz(1000);
                    return w;
                },
                [this](const v1::Control&, std::int64_t) {
                    ++controls;
                    v1::ControlReply r;
                    r.set_ok(true);
                    return r;
                }};
    }
};

client::Options quiet() {
    client::Options o;
    o.subscription.set_no_frames(true);
    o.timeout = 500ms;
    return o;
}

} // namespace

// A Hello flood's builds once kept every Control waiting on the one worker thread: a
// session past its Welcome is answered while another's build cannot finish.
TEST(ServerWelcomes, AControlIsAnsweredWhileAWelcomeBuildIsStuck) {
    HeldWelcomes daemon;
    server::ServerConfig config;
    const std::string sock =
        (std::filesystem::temp_directory_path() / ("handd-welcomes-" + std::to_string(getpid())))
            .string();
    config.listen = {wire::Endpoint::unix(sock)};
    config.auth_token = "sesame";
    server::Server s(config, daemon.hooks());
    s.start();
    // Before the server stops, whatever failed: a build still stuck would hold the stop.
    struct Release {
        HeldWelcomes& d;
        ~Release() { d.release(); }
    } release{daemon};
    client::Client operator_;
    operator_.connect("unix:" + sock, quiet());
    daemon.hold = true;
    client::Client stuck;
    EXPECT_THROW(stuck.connect("unix:" + sock, quiet()), std::runtime_error); // no Welcome
    ASSERT_EQ(daemon.builds.load(), 2);
    v1::Control c;
    c.mutable_reset_contacts();
    const v1::ControlReply reply = operator_.control(c);
    EXPECT_TRUE(reply.ok()) << reply.message();
    EXPECT_EQ(daemon.controls.load(), 1);
    daemon.release();
    s.stop();
}
