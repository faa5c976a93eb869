// Where the writer thread puts log lines: stderr, or the systemd journal with structured fields.
#pragma once

#include <string>
#include <vector>

#include "daemon/log/record.hpp"

namespace handd::log {

// Called from the writer thread only (one at a time): a sink may block without delaying
// anyone but the writer.
class Sink {
public:
    virtual ~Sink() = default;
    virtual void write(const Record& record) = 0;
    virtual void flush() {}
};

// "[2026-12-15 08:20:39.123] [server] [warn] text\n", one write(2) per line so lines of
// several processes sharing a pipe do not interleave.
class StderrSink final : public Sink {
public:
    void write(const Record& record) override;
};

// sd_journal_sendv with MESSAGE, PRIORITY (syslog, from the level), SYSLOG_IDENTIFIER=handd
// and HANDD_CATEGORY; a line the journal refuses goes to stderr instead.
class JournalSink final : public Sink {
public:
    void write(const Record& record) override;
};

std::string stderrLine(const Record& record);
// The journal fields of a record, "NAME=value" each, in the order sent.
std::vector<std::string> journalFields(const Record& record);

// True when stderr is the journal's stream for this process: $JOURNAL_STREAM names the
// device and inode of stderr (systemd.exec(5)). Then logging to the journal directly keeps
// priorities and fields that a stream would lose.
bool stderrIsJournal();

} // namespace handd::log
