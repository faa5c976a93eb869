// The Client's Control helpers against a server that answers each Control with what it
// received: each helper sends its own command, with the options' token, and a refusal throws
// the server's text.
// links: handd_client handd_wire
#include <atomic>
#include <filesystem>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include "handd/client.hpp"
#include "tests/unit/client/unix_listener.hpp"
#include "wire/framing.hpp"

using namespace handd;
using namespace std::chrono_literals;

namespace {

// One client on a Unix socket: Welcome after its Hello, then for each Control a reply whose
// status.daemon_version is the Control as it came (request id aside), refused (ok false,
// "refused: ...") when its token is "wrong"; an event before each reply, and a frame.
class EchoServer {
public:
    EchoServer() {
        thread_ = std::thread([this] { serve(); });
    }
    ~EchoServer() { thread_.join(); }
    std::string endpoint() const { return listener_.endpoint(); }

private:
    static v1::ServerMessage answer(const v1::ClientMessage& in) {
        v1::ServerMessage out;
        if (in.has_hello()) {
            out.mutable_welcome()->set_protocol_major(in.hello().protocol_major());
        } else if (in.has_ping()) {
            out.mutable_pong()->set_client_time_ns(in.ping().client_time_ns());
            out.mutable_pong()->mutable_server()->set_monotonic_ns(in.ping().client_time_ns() +
                                                                   1000);
        } else if (in.has_control()) {
            v1::Control echo = in.control();
            echo.clear_request_id();
            auto& reply = *out.mutable_control_reply();
            reply.set_request_id(in.control().request_id());
            reply.set_ok(echo.auth_token() != "wrong");
            reply.set_message(reply.ok() ? "done" : "refused: " + echo.ShortDebugString());
            reply.mutable_status()->set_daemon_version(echo.ShortDebugString());
            reply.mutable_calibration()->set_layout(echo.ShortDebugString());
        }
        return out;
    }

    void serve() {
        const int fd = listener_.accept();
        if (fd < 0)
            return;
        wire::DelimitedReader reader(1 << 20);
        char buf[4096];
        pollfd p{fd, POLLIN, 0};
        while (::poll(&p, 1, 5000) == 1) {
            const ssize_t n = ::read(fd, buf, sizeof(buf));
            if (n <= 0)
                break;
            reader.append(buf, static_cast<std::size_t>(n));
            std::string_view bytes;
            while (reader.next(bytes) == wire::ReadStatus::Message) {
                v1::ClientMessage in;
                in.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()));
                std::string out;
                if (in.has_control() || in.has_ping()) { // a frame and an event read first
                    v1::ServerMessage frame, event;
                    frame.mutable_frame()->set_seq(++seq_);
                    event.mutable_event()->set_monotonic_ns(seq_);
                    wire::appendDelimited(frame, out);
                    wire::appendDelimited(event, out);
                }
                wire::appendDelimited(answer(in), out);
                (void)::write(fd, out.data(), out.size());
            }
        }
        ::close(fd);
    }

    handd::testing::UnixListener listener_{"helpers"};
    std::uint64_t seq_ = 0;
    std::thread thread_;
};

struct Helpers : ::testing::Test {
    void SetUp() override {
        client::Options o;
        o.auth_token = "sesame";
        c.connect(server.endpoint(), o);
    }
    EchoServer server;
    client::Client c;
};

} // namespace

TEST_F(Helpers, EachSendsItsOwnCommandWithTheToken) {
    EXPECT_EQ(c.status().daemon_version(), R"(auth_token: "sesame" status { })");
    EXPECT_EQ(c.setParameter(v1::PARAMETER_KT, 0.25).daemon_version(),
              R"(auth_token: "sesame" set_parameter { parameter: PARAMETER_KT number: 0.25 })");
    EXPECT_EQ(c.setParameter(v1::PARAMETER_MU_MAX, 0.5, 2).daemon_version(),
              R"(auth_token: "sesame" set_parameter { parameter: PARAMETER_MU_MAX number: 0.5 )"
              R"(object_id: 2 })");
    EXPECT_EQ(
        c.setParameter(v1::MODE_GRASP).daemon_version(),
        R"(auth_token: "sesame" set_parameter { parameter: PARAMETER_MODE mode: MODE_GRASP })");
    EXPECT_EQ(c.setParameter(v1::MOMENT_WEIGHTING_INVERSE_SQUARE).daemon_version(),
              R"(auth_token: "sesame" set_parameter { parameter: PARAMETER_WEIGHTING )"
              R"(weighting: MOMENT_WEIGHTING_INVERSE_SQUARE })");
    EXPECT_EQ(c.setParameter(v1::MU_OVER_TAU).daemon_version(),
              R"(auth_token: "sesame" set_parameter { parameter: PARAMETER_MU_OVER )"
              R"(mu_over: MU_OVER_TAU })");
    EXPECT_EQ(c.setParameter(v1::TORSOR_MEAN).daemon_version(),
              R"(auth_token: "sesame" set_parameter { parameter: PARAMETER_TORSOR )"
              R"(torsor: TORSOR_MEAN })");
    EXPECT_EQ(c.setParameter(v1::TRACKER_FILTER_ONE_EURO).daemon_version(),
              R"(auth_token: "sesame" set_parameter { parameter: PARAMETER_TRACKER_FILTER )"
              R"(tracker_filter: TRACKER_FILTER_ONE_EURO })");
    EXPECT_EQ(c.resetContacts().daemon_version(), R"(auth_token: "sesame" reset_contacts { })");
    EXPECT_EQ(c.calibrate(v1::CALIBRATION_POSE_FIST).layout(),
              R"(auth_token: "sesame" calibrate { pose: CALIBRATION_POSE_FIST })");
    EXPECT_EQ(c.calibrate(v1::CALIBRATION_POSE_FLAT, 1).layout(),
              R"(auth_token: "sesame" calibrate { pose: CALIBRATION_POSE_FLAT hand: 1 })");
    v1::Object ball;
    ball.set_id(7);
    EXPECT_EQ(c.loadScene({ball}).daemon_version(),
              R"(auth_token: "sesame" load_scene { objects { id: 7 } })");
    EXPECT_EQ(c.loadScene({}).daemon_version(), R"(auth_token: "sesame" load_scene { })");
    c.close();
}

TEST(HelpersRefused, ARefusalThrowsTheServersText) {
    EchoServer server;
    client::Options o;
    o.auth_token = "wrong";
    client::Client c;
    c.connect(server.endpoint(), o);
    try {
        c.setParameter(v1::PARAMETER_KT, 0.5);
        ADD_FAILURE() << "no ControlRefused";
    } catch (const client::ControlRefused& e) {
        EXPECT_EQ(std::string(e.what()),
                  R"(refused: auth_token: "wrong" set_parameter { parameter: PARAMETER_KT )"
                  R"(number: 0.5 })");
        EXPECT_FALSE(e.reply().ok());
        EXPECT_EQ(e.reply().message(), e.what());
    }
    EXPECT_THROW(c.status(), client::ControlRefused);
    // control() returns a refusal as it came.
    v1::Control status;
    status.mutable_status();
    EXPECT_FALSE(c.control(status).ok());
    c.close();
}

// The events read while a helper waits for its reply wait for next(), in order; the frames
// read meanwhile are dropped.
TEST_F(Helpers, EventsReadMeanwhileAreKeptFramesDropped) {
    c.status();
    c.ping();
    v1::ServerMessage m;
    ASSERT_TRUE(c.next(m, 1s));
    ASSERT_TRUE(m.has_event());
    EXPECT_EQ(m.event().monotonic_ns(), 1);
    ASSERT_TRUE(c.next(m, 1s));
    ASSERT_TRUE(m.has_event());
    EXPECT_EQ(m.event().monotonic_ns(), 2);
    EXPECT_FALSE(c.next(m, 200ms)); // nothing else: the two frames went
    const client::ClockOffset clock = c.clockOffset();
    EXPECT_GT(clock.round_trip_ns, 0);
    // The server's clock reads 1 us past what this side sent: offset = 1 us - half the trip.
    EXPECT_EQ(clock.offset_ns, 1000 - clock.round_trip_ns / 2);
    c.close();
}
