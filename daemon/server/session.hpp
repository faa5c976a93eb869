// One client connection: reads its messages, writes its replies and frames.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <deque>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <asio.hpp>

#include "daemon/server/admission.hpp"
#include "daemon/server/client_input.hpp"
#include "daemon/server/every_frame_queue.hpp"
#include "daemon/server/latest_frame.hpp"
#include "daemon/server/send_batch.hpp"
#include "daemon/server/session_context.hpp"
#include "daemon/server/subscription.hpp"
#include "daemon/server/tls_stream.hpp"
#include "wire/framing.hpp"

namespace handd::server {

// All methods run on the io thread; nothing here locks. What a session sends when is its
// delivery policy's (EveryFrameQueue, LatestFrame: pure, tested alone); the session owns the
// socket, the timers and the writes. Reading and the handshake are in session.cpp, frames and
// writes in session_output.cpp, what bounds a LATEST frame's age in latest_output.cpp.
class Session : public std::enable_shared_from_this<Session>, public SendBatch::Sink {
public:
    using Socket = asio::generic::stream_protocol::socket;

    // `peer_key` says who the limits see (its `own`: a Unix peer of the daemon's uid or root,
    // authorised for Control, and trusted with the larger message cap from the start).
    // `tls`: the connection came in on a tls:// listener; start() handshakes first, and every
    // byte goes through TLS (written by Asio, never in the tick's batch).
    Session(Socket socket, SessionContext& shard, std::uint64_t id, PeerKey peer_key,
            std::string peer, std::shared_ptr<TlsContext> tls = nullptr);

    void start();
    // Refused by a full budget (`text` names it): Goodbye(SERVER_FULL) at once, or on a
    // tls:// session once its handshake is done, within the handshake deadline (without
    // TLS there is nothing to say it through).
    void refuse(std::string text);

    // A tick's frame, offered before it is encoded for anyone.
    enum class Offer {
        Skip,  // not wanted: not streaming, no frames, or off the decimation grid
        Held,  // LATEST: waits, unencoded, for its gates (a newer frame replaces it)
        Write, // wants the frame's bytes for its contents now: deliverFrame
    };
    Offer offerFrame(const std::shared_ptr<const v1::Frame>& frame);
    // Which bytes of a frame it is given (docs/protocol.md, Object deltas): the frame as the
    // loop made it (`objects` false: it lists every object, or the objects changed since the
    // frame this session was given last), or one with its objects from the shard's mirror,
    // those changed after `base` (0: every object; a session's first frame, a SceneRequest's,
    // every frame of a session before minor 8).
    struct FrameNeed {
        bool objects = false;
        std::uint64_t base = 0;
    };
    FrameNeed frameNeed(const v1::Frame& frame) const;
    // The first minor whose sessions are sent object deltas.
    static constexpr std::uint32_t kDeltasMinor = 8;
    // The earliest tick time (CLOCK_MONOTONIC) of a frame this session may want: 0 for any
    // frame, kNoFrameWanted for none. Frames before it need not even wake the io thread.
    static constexpr std::int64_t kNoFrameWanted = std::numeric_limits<std::int64_t>::max();
    std::int64_t wantsFrameAt() const;
    // Streaming, and every frame matters to it (a logger, a renderer without a rate or
    // decimated): its io thread is woken every tick whatever the others want.
    bool wantsEveryFrame() const;
    // The bytes (subscription().contents) of the frame offerFrame said Write for. With a
    // batch, the write joins the tick's batch; without, it goes through Asio at once.
    void deliverFrame(std::uint64_t seq, const wire::SharedBytes& bytes, SendBatch* batch);
    // Welcome, replies, events: a separate lane, sent before frames.
    void deliver(wire::SharedBytes message);
    // An event to every session: one that comes while this session's Welcome is being made
    // waits and follows the Welcome, so a scene changed meanwhile is not missed.
    void deliverEvent(const wire::SharedBytes& message);
    // Sends Goodbye, then closes once it is written (or the write times out).
    void goodbye(v1::GoodbyeReason reason, const std::string& text, DisconnectReason why);
    // The same, after the frames an EVERY_FRAME session has queued (the daemon stopping: a
    // logger gets its stream to the end); no frame is taken meanwhile.
    void goodbyeAfterQueued(v1::GoodbyeReason reason, const std::string& text,
                            DisconnectReason why);
    // Its Goodbye is written (the session only lingers for its peer to close), or it is closed.
    bool doneSpeaking() const { return closed_ || said_goodbye_; }
    bool closed() const { return closed_; }
    // EVERY_FRAME frames still queued for it (Server::stop tells those it could not send).
    std::size_t framesQueued() const;
    // Closes now, without a word.
    void close(DisconnectReason why);
    // The shard's sweep, every LatestFrame::kRetry: a LATEST frame a gate holds is looked at
    // again without a tick (should none come, a paused daemon: then it is due by the clock).
    void lookAgain();

    bool streaming() const { return streaming_ && !closing_ && !ending(); }
    bool wantsEvents() const { return (streaming_ || welcome_pending_) && !closing_ && !ending(); }
    bool wantsFrames() const { return streaming_ && !closing_ && !ending() && !sub_.no_frames; }
    const SessionSubscription& subscription() const { return sub_; }
    std::uint64_t id() const { return id_; }
    const std::string& peer() const { return peer_; }
    const PeerKey& peerKey() const { return peer_key_; }
    bool admitted() const { return admitted_; }
    void setAdmitted() { admitted_ = true; }
    // Refused, and holding one of Admission's refusals while its Goodbye is told.
    bool refusing() const { return refusing_; }
    void setRefusing() { refusing_ = true; }
    // LATEST frames replaced, while due, by a newer one (a gate still held the last one).
    std::uint64_t conflated() const { return conflated_; }
    // Paced: how often its frames' loop times showed a queue in the link (QueueWatch).
    std::uint64_t linkQueued() const { return latest_ ? latest_->queueWatch().queued() : 0; }

private:
    using Clock = std::chrono::steady_clock;

    // ---- session.cpp: input
    void doRead();
    void onRead(std::error_code ec, std::size_t n);
    void onTlsHandshake(std::error_code ec);
    bool needsReadToken() const;
    void resumeReading();
    void processInput();
    void onInput(ClientInput input);
    void onHello(const v1::Hello& hello);
    void onControl(v1::Control control, const std::string& reply_error);
    void onPing(const v1::Ping& ping);
    void refuseControl(const v1::Control& control);
    void controlAnswered(wire::SharedBytes reply);
    void answerAfter(wire::SharedBytes reply, std::chrono::milliseconds delay);
    bool authorised(const v1::Control& control) const;
    bool inputPaused() const;
    void updateDeadline(bool completed_one);
    void armDeadline(std::chrono::milliseconds after, std::string text, DisconnectReason why);

    // ---- session_output.cpp: frames, the reply lane, writes
    void startStreaming();
    void releaseQueued();
    void maybeWrite(SendBatch* batch = nullptr);
    void gatherFrames();
    void onBatchedWrite(long result, SendBatch& batch) override;
    // Hands the in-flight messages, less the `written` bytes already out, to Asio.
    void writeAsync(std::size_t written);
    void armWriteDeadline();
    void writeSome();
    void onWroteSome(std::error_code ec, std::size_t n);
    void onAsyncWritten(std::error_code ec);
    void wrote();
    void finishGracefully();
    void queueGoodbye(wire::SharedBytes bytes, DisconnectReason why);
    bool ending() const { return ending_goodbye_ != nullptr; }
    // Half-closed: all it asked for answered and written. Then it closes.
    bool owesNothing() const;
    void onPeerShut();
    bool endedInsideAMessage();
    // ---- latest_output.cpp: what bounds a LATEST session's age
    void limitKernelQueue();
    bool kernelBusy() const;
    LatestFrame::Verdict latestGate();
    void gatherLatest();
    void onFrameRead(std::uint64_t seq);
    std::int64_t measureLink();
    // ---- session_deltas.cpp: object deltas
    void onSceneRequest();
    // Frame `seq` went to this session (queued whole, or taken to be written): the next lists
    // the objects changed since it.
    void frameGiven(std::uint64_t seq);
    // A LATEST frame of a decimated session waits encoded: the off-grid frames that follow
    // it move the shard's mirror on, which then no longer is the frame's.
    void encodeHeldNow(const v1::Frame& frame);

    Socket socket_;
    // The context its TLS was made from, kept while it lives: a reload may replace the
    // server's for the sessions that come after.
    std::shared_ptr<TlsContext> tls_context_;
    std::unique_ptr<TlsStream> tls_; // tls:// sessions alone
    bool tls_ready_ = false;         // handshaken: until then nothing is written through TLS
    std::string tls_out_;            // the in-flight messages in one piece: fewer records
    SessionContext& shard_;
    ServerState& server_;
    const ServerConfig& config_;
    std::uint64_t id_;
    PeerKey peer_key_;
    std::string peer_;
    std::string name_;
    bool admitted_ = false;
    bool refusing_ = false;
    std::optional<std::string> refusal_; // refuse()'s text, told after the TLS handshake
    bool trusted_ = false;               // authorised once: the larger message cap applies

    wire::DelimitedReader reader_;
    std::array<char, 8192> read_buf_{};
    bool reading_ = false;
    std::uint64_t deadline_generation_ = 0;
    bool deadline_armed_ = false;
    asio::steady_timer deadline_timer_;

    bool hello_seen_ = false;
    bool streaming_ = false; // Welcome queued: frames may follow
    // Hello seen, the Welcome not yet made: nothing but a Goodbye is written meanwhile, so
    // replies, pongs and events queued in the while follow the Welcome.
    bool welcome_pending_ = false;
    // The peer shut its sending side (EOF): no more input; what it asked for is still owed,
    // and the session closes once that is written (or at the half-close deadline).
    bool peer_shut_ = false;
    bool closing_ = false; // Goodbye queued: nothing else is sent
    // goodbyeAfterQueued's Goodbye, held while the queued frames go first (ending()); null
    // once queued, when closing_ takes over.
    wire::SharedBytes ending_goodbye_;
    DisconnectReason ending_why_ = DisconnectReason::Shutdown;
    bool said_goodbye_ = false; // the Goodbye written, the send side shut
    bool closed_ = false;
    std::atomic<bool> gone_{false}; // closed_, for the Welcome's thread: its build is skipped
    DisconnectReason close_reason_ = DisconnectReason::PeerClosed;
    SessionSubscription sub_;
    int controls_pending_ = 0; // in the daemon's hands, or refusals held by the back-off

    std::deque<wire::SharedBytes> control_;
    std::deque<wire::SharedBytes> pongs_;
    // Frames held (queued, waiting, in flight) against the shared budget. Before the
    // policies, which release into it when they go.
    FrameAccount account_;
    std::optional<EveryFrameQueue> every_; // EVERY_FRAME sessions, from the Hello on
    std::optional<LatestFrame> latest_;    // LATEST ones
    std::uint64_t conflated_ = 0;
    bool deltas_ = false;              // Hello's minor >= kDeltasMinor
    std::uint64_t last_frame_seq_ = 0; // the frame given last (frameGiven), 0: none yet
    bool scene_requested_ = false;     // the next frame given lists every object
    bool looking_again_ = false;       // lookAgain() runs: a held frame may be due by the clock
    std::int64_t link_measured_until_ns_ = 0; // paced TCP: the window's round trip, until then

    bool writing_ = false;
    std::uint64_t write_generation_ = 0;
    int write_unread_ = -1; // unreadBytes() when the write deadline was last set
    std::vector<wire::SharedBytes> inflight_;
    std::vector<asio::const_buffer> buffers_;
    std::vector<iovec> iov_;
    std::size_t inflight_bytes_ = 0;
    std::size_t inflight_charged_ = 0; // bytes of frames in flight, charged to account_
    std::uint64_t inflight_frames_ = 0;
    asio::steady_timer write_timer_;
    asio::steady_timer linger_timer_;
};

} // namespace handd::server
