// Where the writer thread puts log lines: stderr, or the systemd journal with structured fields.
#include "daemon/log/sink.hpp"

#include <cstdio>
#include <cstdlib>
#include <ctime>

#include <sys/stat.h>
#include <sys/uio.h>
#include <systemd/sd-journal.h>
#include <unistd.h>

#include <fmt/format.h>

namespace handd::log {

std::string stderrLine(const Record& record) {
    const std::time_t seconds = static_cast<std::time_t>(record.wall_ns / 1'000'000'000);
    const auto millis = static_cast<int>((record.wall_ns / 1'000'000) % 1000);
    std::tm tm{};
    localtime_r(&seconds, &tm);
    char stamp[32];
    std::strftime(stamp, sizeof(stamp), "%Y-%m-%d %H:%M:%S", &tm);
    return fmt::format("[{}.{:03}] [{}] [{}] {}\n", stamp, millis, categoryName(record.category),
                       levelName(record.level), record.view());
}

void StderrSink::write(const Record& record) {
    const std::string line = stderrLine(record);
    std::size_t done = 0;
    while (done < line.size()) {
        const ssize_t n = ::write(STDERR_FILENO, line.data() + done, line.size() - done);
        if (n <= 0)
            return; // stderr closed or broken: nowhere left to say so
        done += static_cast<std::size_t>(n);
    }
}

std::vector<std::string> journalFields(const Record& record) {
    return {"MESSAGE=" + std::string(record.view()),
            "PRIORITY=" + std::to_string(syslogPriority(record.level)), "SYSLOG_IDENTIFIER=handd",
            "HANDD_CATEGORY=" + std::string(categoryName(record.category))};
}

void JournalSink::write(const Record& record) {
    const std::vector<std::string> fields = journalFields(record);
    iovec iov[4];
    for (std::size_t i = 0; i < fields.size(); ++i)
        iov[i] = {const_cast<char*>(fields[i].data()), fields[i].size()};
    if (sd_journal_sendv(iov, static_cast<int>(fields.size())) < 0) {
        StderrSink fallback;
        fallback.write(record);
    }
}

bool stderrIsJournal() {
    const char* stream = std::getenv("JOURNAL_STREAM");
    if (stream == nullptr)
        return false;
    unsigned long long dev = 0, ino = 0;
    if (std::sscanf(stream, "%llu:%llu", &dev, &ino) != 2)
        return false;
    struct stat st {};
    if (fstat(STDERR_FILENO, &st) != 0)
        return false;
    return static_cast<unsigned long long>(st.st_dev) == dev &&
           static_cast<unsigned long long>(st.st_ino) == ino;
}

} // namespace handd::log
