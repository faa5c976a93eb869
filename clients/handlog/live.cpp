// handlog's live mode: subscribe, print each frame (JSON or CSV), optionally record.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>

#include "clients/handlog/commands.hpp"
#include "clients/handlog/formats.hpp"
#include "clients/handlog/json/frame_json.hpp"
#include "clients/handlog/output.hpp"
#include "handd/client.hpp"
#include "recording/session/session_recording.hpp"

namespace handd::handlog {

namespace {

using namespace std::chrono_literals;

std::atomic<bool> g_stop{false};

void onSignal(int) {
    g_stop = true;
}

client::Options optionsFor(const LiveOptions& o, std::uint32_t decimation) {
    client::Options c;
    c.client_name = "handlog";
    c.tls_ca_file = o.tls_ca;
    c.tls_cert_file = o.tls_cert;
    c.tls_key_file = o.tls_key;
    c.read_token = o.read_token;
    c.subscription.set_delivery(o.every_frame || !o.record.empty() ? v1::DELIVERY_EVERY_FRAME
                                                                   : v1::DELIVERY_LATEST);
    c.subscription.set_decimation(decimation);
    c.max_rate_hz = 0; // a logger, not a display: the latest at each read, however fast
    // What changed since the frame printed before, unless every object is asked for: a row of
    // a 10,000-object scene then costs what moved.
    c.complete_objects = o.all_objects;
    for (const auto content : o.contents)
        c.subscription.add_contents(content);
    return c;
}

// Where frames go: JSON lines or CSV rows, both through one batched, checked stdout.
class FrameOutput {
public:
    FrameOutput(Format format, const v1::Welcome& welcome)
        : format_(format) {
        if (format_ == Format::Csv) {
            csv_ = std::make_unique<CsvTable>(welcome);
            csv_->header(row_);
            takeRow();
        }
    }
    void frame(const v1::Frame& f) {
        if (format_ == Format::Json) {
            appendJsonLine(f, out_.text());
            out_.endLine();
        } else if (csv_) {
            csv_->row(f, row_);
            takeRow();
        }
    }
    // Before waiting for the socket: what is buffered goes out. false: stdout failed.
    bool flush() { return out_.flush(); }
    // The error to say, or empty: a closed pipe (`handlog | head`) is a reader's choice.
    std::string errorText() const {
        return out_.ok() || out_.error() == EPIPE ? std::string() : out_.errorText();
    }

private:
    void takeRow() {
        out_.append(row_.view());
        row_.str({});
    }
    Format format_;
    std::unique_ptr<CsvTable> csv_;
    std::ostringstream row_;
    StdoutBuffer out_;
};

// handlog's exit status when stdout failed, saying why unless the reader just closed it.
int stdoutFailed(const FrameOutput& output) {
    if (const std::string error = output.errorText(); !error.empty())
        std::cerr << "handlog: " << error << '\n';
    return 1;
}

// "1.02 s": how long the stream lasted; "8 s", "0.5 s": a --duration as given.
std::string seconds(double s, bool fixed) {
    std::ostringstream text;
    if (fixed)
        text << std::fixed << std::setprecision(2);
    text << s << " s";
    return text.str();
}

// The stream ended (the daemon stopped, was killed, or dropped this logger). What was asked
// was had only when a --duration is over or, with neither --count nor --duration ("until the
// daemon stops"), when the daemon said it was stopping; else the log is cut short, and how far
// it got is said. nullopt: complete.
std::optional<std::string> cutShort(const LiveOptions& o, const client::Client& c,
                                    std::uint64_t frames, double elapsed_s) {
    if (o.duration_s > 0.0 && elapsed_s >= o.duration_s)
        return std::nullopt;
    std::ostringstream why;
    if (o.count == 0 && o.duration_s == 0.0) {
        if (c.goodbye() && c.goodbye()->reason() == v1::GOODBYE_REASON_SHUTDOWN)
            return std::nullopt;
        why << "the stream ended without the daemon's stop ("
            << (c.goodbye() ? "Goodbye " + v1::GoodbyeReason_Name(c.goodbye()->reason())
                            : std::string("no Goodbye"))
            << ") after " << frames << " frames and " << seconds(elapsed_s, true);
        return why.str();
    }
    why << "the stream ended after ";
    if (o.count > 0)
        why << frames << " of the " << o.count << " frames asked (--count)";
    if (o.count > 0 && o.duration_s > 0.0)
        why << " and ";
    if (o.duration_s > 0.0) {
        why << seconds(elapsed_s, true) << " of the " << seconds(o.duration_s, false)
            << " asked (--duration)";
        if (o.count == 0)
            why << ", " << frames << " frames";
    }
    return why.str();
}

} // namespace

int runLive(const LiveOptions& o) {
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::signal(SIGPIPE, SIG_IGN); // main's too: `handlog | head` is EPIPE, exit 1

    client::Client c;
    c.connect(o.connect, optionsFor(o, 1));
    if (o.rate_hz > 0.0) {
        // The tick rate is known only from the Welcome: ask again with the decimation.
        const double tick = c.welcome().tick_rate_hz();
        // Bounded before the cast: a tiny rate (1e-9 Hz) gives a decimation beyond uint32.
        const auto n = static_cast<std::uint32_t>(
            std::clamp(std::round(tick / o.rate_hz), 1.0,
                       static_cast<double>(std::numeric_limits<std::uint32_t>::max())));
        if (n > 1)
            c.connect(o.connect, optionsFor(o, n));
    }

    std::unique_ptr<recording::SessionRecordingWriter> recording;
    if (!o.record.empty())
        recording = std::make_unique<recording::SessionRecordingWriter>(o.record, c.welcome());
    FrameOutput output(o.format, c.welcome());

    const auto start = std::chrono::steady_clock::now();
    std::uint64_t frames = 0;
    v1::ServerMessage m;
    std::string raw;
    while (!g_stop) {
        if (o.duration_s > 0.0 &&
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >=
                o.duration_s)
            break;
        // Messages already read come first; only before waiting is the output flushed, so a
        // busy stream is written in batches and an idle one line by line.
        bool got = c.next(m, 0ms, recording ? &raw : nullptr);
        if (!got && c.connected()) {
            if (!output.flush())
                return stdoutFailed(output);
            got = c.next(m, 200ms, recording ? &raw : nullptr);
        }
        if (!got) {
            if (!c.connected()) {
                const double elapsed_s =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
                if (!output.flush())
                    return stdoutFailed(output);
                if (c.goodbye())
                    std::cerr << "handlog: server said goodbye: " << c.goodbye()->message() << '\n';
                else
                    std::cerr << "handlog: connection closed\n";
                const auto cut = cutShort(o, c, frames, elapsed_s);
                if (cut)
                    std::cerr << "handlog: log incomplete: " << *cut << '\n';
                if (recording)
                    recording->close(); // what it holds is kept, cut short or not
                return cut ? kCutShortExit : 0;
            }
            continue;
        }
        if (recording && (m.has_frame() || m.has_event()))
            recording->writeRaw(raw);
        if (m.has_frame()) {
            output.frame(m.frame());
            if (++frames == o.count)
                break;
        } else if (m.has_event() || m.has_goodbye()) {
            // Events go to stderr so stdout stays one Frame object per line.
            std::cerr << jsonLine(m) << '\n';
        }
    }
    if (!output.flush())
        return stdoutFailed(output);
    if (recording)
        recording->close(); // throws what a write or the close met: main says it, exit 1
    return 0;
}

} // namespace handd::handlog
