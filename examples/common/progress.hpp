#pragma once
// Console progress for the long stages of the main job: a line per stage and
// a bar that redraws in place (plain lines when the output is not a terminal).

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>

namespace paper {

class stage_log {
public:
    explicit stage_log(int stages) : stages_(stages), start_(clock::now()) {}

    void begin(const std::string& what) {
        ++current_;
        stage_start_ = clock::now();
        std::printf("[%d/%d] %s\n", current_, stages_, what.c_str());
        std::fflush(stdout);
    }
    void done(const std::string& summary) const {
        std::printf("      %s (%.2f s)\n", summary.c_str(), seconds_since(stage_start_));
        std::fflush(stdout);
    }
    [[nodiscard]] double total_seconds() const { return seconds_since(start_); }

private:
    using clock = std::chrono::steady_clock;
    static double seconds_since(clock::time_point t) {
        return std::chrono::duration<double>(clock::now() - t).count();
    }
    int stages_;
    int current_ = 0;
    clock::time_point start_, stage_start_;
};

class progress_bar {
public:
    progress_bar(std::string label, long total)
        : label_(std::move(label)), total_(total > 0 ? total : 1), tty_(isatty(fileno(stdout)) != 0) {}
    ~progress_bar() { finish(); }

    void update(long done) {
        const int pct = static_cast<int>(100 * std::min(done, total_) / total_);
        if (pct == shown_) return;
        shown_ = pct;
        if (tty_) {
            const int width = 30, filled = pct * width / 100;
            std::printf("\r      %-22s [%s%s] %3d%%", label_.c_str(), std::string(static_cast<std::size_t>(filled), '#').c_str(),
                        std::string(static_cast<std::size_t>(width - filled), '.').c_str(), pct);
            std::fflush(stdout);
        } else if (pct % 25 == 0) {
            std::printf("      %s: %d%%\n", label_.c_str(), pct);
        }
    }
    void finish() {
        if (finished_) return;
        finished_ = true;
        update(total_);
        if (tty_) std::printf("\n");
        std::fflush(stdout);
    }

private:
    std::string label_;
    long total_;
    bool tty_;
    int shown_ = -1;
    bool finished_ = false;
};

}  // namespace paper
