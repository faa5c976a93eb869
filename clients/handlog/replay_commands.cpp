// handlog play / convert: a recording back to JSON lines or to a CSV file.
#include <cerrno>
#include <cstring>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include <fcntl.h>
#include <unistd.h>

#include "clients/handlog/commands.hpp"
#include "clients/handlog/formats.hpp"
#include "clients/handlog/json/frame_json.hpp"
#include "clients/handlog/output.hpp"
#include "clients/handlog/progress_bar.hpp"
#include "handd/scene.hpp"
#include "recording/session/session_recording.hpp"

namespace handd::handlog {

namespace {

// The scene kept through a recording's frames, as the live client keeps it: a recording of a
// daemon of minor 8 holds deltas, each on the frame recorded before it.
class RecordedScene {
public:
    RecordedScene(const v1::Welcome& welcome, bool all_objects)
        : keeping_(all_objects && client::carriesObjects(welcome.subscription())) {}
    void frame(v1::Frame& f) {
        if (keeping_)
            scene_.applyAndFill(f);
    }

private:
    bool keeping_;
    client::KeptScene scene_;
};

} // namespace

// As the live logger prints: frames on stdout, events (a scene change among them) on stderr
// as ServerMessage lines.
int runPlay(const std::string& file, bool all_objects) {
    recording::SessionRecordingReader reader(file);
    RecordedScene scene(reader.welcome(), all_objects);
    v1::ServerMessage m;
    StdoutBuffer out;
    while (reader.next(m) && out.ok())
        if (m.has_frame()) {
            scene.frame(*m.mutable_frame());
            appendJsonLine(m.frame(), out.text());
            out.endLine();
        } else if (m.has_event()) {
            out.flush(); // the frames before it first, when both go to one terminal
            std::cerr << jsonLine(m) << '\n';
        }
    if (out.flush())
        return 0;
    if (out.error() != EPIPE)
        std::cerr << "handlog: " << out.errorText() << '\n';
    return 1;
}

// The CSV file through the same checked buffer as stdout: a full disk is an error, exit 1,
// not a table silently cut short.
int runConvert(const std::string& file, const std::string& csv_out, bool all_objects) {
    recording::SessionRecordingReader reader(file);
    RecordedScene scene(reader.welcome(), all_objects);
    const int fd = ::open(csv_out.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0)
        throw std::runtime_error("cannot create '" + csv_out + "': " + std::strerror(errno));
    std::uint64_t rows = 0;
    std::string error;
    {
        OutputBuffer out(fd, csv_out);
        std::ostringstream row;
        CsvTable table(reader.welcome());
        table.header(row);
        ProgressBar bar(std::cerr, reader.fileSize());
        v1::ServerMessage m;
        while (out.ok() && reader.next(m)) {
            if (!m.has_frame())
                continue;
            scene.frame(*m.mutable_frame());
            table.row(m.frame(), row);
            out.append(row.view());
            row.str({});
            if (++rows % 256 == 0)
                bar.update(reader.position());
        }
        out.append(row.view()); // the header, when there was no frame
        if (!out.flush())
            error = out.errorText();
        else
            bar.finish();
    }
    if (::close(fd) != 0 && error.empty())
        error = csv_out + ": close failed: " + std::strerror(errno);
    if (!error.empty())
        throw std::runtime_error(error);
    std::cerr << rows << " frames written to " << csv_out << '\n';
    return 0;
}

} // namespace handd::handlog
