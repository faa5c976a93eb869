// SessionRecordingReader on a file it cannot read says why, as the daemon says it of its own
// files: the system's reason, or what the path is when it is not a regular file (a FIFO is
// refused at once, not waited on).
// links: handd_recording_session
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include "recording/session/session_recording.hpp"

using handd::recording::SessionRecordingReader;

namespace {

class SessionRecordingReaderErrors : public ::testing::Test {
protected:
    void SetUp() override {
        char tmpl[] = "/tmp/session-reader-XXXXXX";
        ASSERT_NE(mkdtemp(tmpl), nullptr);
        dir_ = tmpl;
    }
    void TearDown() override { std::filesystem::remove_all(dir_); }

    // What the reader's constructor threw, or "" when it did not.
    static std::string refusal(const std::string& path) {
        try {
            SessionRecordingReader reader(path);
        } catch (const std::runtime_error& e) {
            return e.what();
        }
        return {};
    }

    std::string dir_;
};

} // namespace

TEST_F(SessionRecordingReaderErrors, AMissingFileSaysNoSuchFile) {
    const std::string path = dir_ + "/missing.hrec";
    EXPECT_EQ(refusal(path), path + ": cannot open the recording: No such file or directory");
}

TEST_F(SessionRecordingReaderErrors, APathThroughAFileSaysNotADirectory) {
    std::ofstream(dir_ + "/file") << "x";
    const std::string path = dir_ + "/file/run.hrec";
    EXPECT_EQ(refusal(path), path + ": cannot open the recording: Not a directory");
}

TEST_F(SessionRecordingReaderErrors, ADirectoryIsSaidToBeOne) {
    EXPECT_EQ(refusal(dir_), dir_ + ": not a regular file (a directory)");
}

TEST_F(SessionRecordingReaderErrors, AFifoIsRefusedWithoutWaitingForAWriter) {
    const std::string path = dir_ + "/rec.fifo";
    ASSERT_EQ(mkfifo(path.c_str(), 0600), 0);
    EXPECT_EQ(refusal(path), path + ": not a regular file (a FIFO)");
}

TEST_F(SessionRecordingReaderErrors, AFileWithoutTheMagicIsNotARecording) {
    const std::string path = dir_ + "/other.txt";
    std::ofstream(path) << "not a recording at all, but long enough\n";
    EXPECT_EQ(refusal(path), "'" + path + "' is not a handd recording");
}
